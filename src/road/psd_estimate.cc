#include "road/psd_estimate.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace halfcar {

PsdEstimate WelchPsd(const Eigen::Ref<const Eigen::VectorXd>& samples, double h,
                     int segment_length) {
  const Eigen::Index total = samples.size();
  if (segment_length < 8 || segment_length > total || !(h > 0)) {
    throw std::invalid_argument("WelchPsd: need 8 <= segment_length <= samples and h > 0");
  }
  const int L = segment_length;
  std::vector<double> window(L);
  double window_power = 0;
  for (int i = 0; i < L; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / L);  // periodic Hann
    window_power += window[i] * window[i];
  }
  const int bins = L / 2 + 1;
  PsdEstimate out;
  out.frequency.resize(bins);
  out.psd = Eigen::VectorXd::Zero(bins);
  for (int b = 0; b < bins; ++b) out.frequency(b) = 2.0 * M_PI * b / (L * h);
  Eigen::FFT<double> fft;
  std::vector<double> segment(L);
  std::vector<std::complex<double>> spectrum;
  const int hop = L / 2;
  for (Eigen::Index start = 0; start + L <= total; start += hop) {
    const double mean = samples.segment(start, L).mean();
    for (int i = 0; i < L; ++i) segment[i] = (samples(start + i) - mean) * window[i];
    fft.fwd(spectrum, segment);
    for (int b = 0; b < bins; ++b) out.psd(b) += std::norm(spectrum[b]);
    ++out.segments;
  }
  // Two-sided per Hz: h |X|^2 / sum w^2; one-sided doubles the interior bins; per rad/s / 2 pi.
  const double scale = h / (window_power * out.segments) / (2.0 * M_PI);
  for (int b = 0; b < bins; ++b) {
    const bool edge = b == 0 || (L % 2 == 0 && b == bins - 1);
    out.psd(b) *= scale * (edge ? 1.0 : 2.0);
  }
  return out;
}

}  // namespace halfcar
