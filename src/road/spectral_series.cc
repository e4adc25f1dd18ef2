#include "road/spectral_series.h"

#include <cmath>
#include <complex>
#include <memory>
#include <stdexcept>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace halfcar {

struct SpectralSamplingWorkspace::Buffers {
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum, signal;  // M-point transform
  Eigen::MatrixXcd base, centred, coef;                  // N x channels coefficients
  Eigen::MatrixXd bessel;                                // (order + 1) x N
  Eigen::VectorXd x, power, tau, previous;
};

namespace {

using cd = std::complex<double>;

// Size of the DFT whose odd bins are the nominal frequencies at spacing h (0 if not integral).
long FftSize(const SpectralSeries& s, double h) {
  if (!(s.spacing > 0) || !(h > 0)) return 0;
  const double m = 4.0 * M_PI / (s.spacing * h);
  const double rounded = std::round(m);
  if (rounded < 1 || rounded > 1e9 || std::abs(m - rounded) > 1e-9 * rounded) return 0;
  return static_cast<long>(rounded);
}

bool SmoothSize(long m) {
  for (long p : {2, 3, 5, 7}) {
    while (m % p == 0) m /= p;
  }
  return m == 1;
}

// J_0(x) .. J_q(x) for 0 <= x <= 2 by Miller's backward recurrence, normalized with
// J_0 + 2 sum J_2m = 1 (std::cyl_bessel_j is ~50x slower and this runs N q times per block).
void BesselSequence(double x, int q, double* j) {
  for (int m = 0; m <= q; ++m) j[m] = 0.0;
  if (x < 1e-300) {
    j[0] = 1.0;
    return;
  }
  const int start = q + 20;  // (x/2)^20 / 20! < 1e-18 for x <= 2: the start error is invisible
  double next = 0.0, current = 1e-300, norm = 0.0;
  for (int m = start; m >= 1; --m) {
    const double previous = 2.0 * m / x * current - next;  // J_{m-1}
    next = current;
    current = previous;
    if (m - 1 <= q) j[m - 1] = current;
    if ((m - 1) % 2 == 0) norm += (m - 1 == 0 ? 1.0 : 2.0) * current;
  }
  for (int m = 0; m <= q; ++m) j[m] /= norm;
}

Eigen::MatrixXd SampleDirect(const SpectralSeries& s, double t0, double h, Eigen::Index count) {
  const Eigen::Index channels = s.coefficient.cols();
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(count, channels);
  for (Eigen::Index j = 0; j < count; ++j) {
    const double t = t0 + static_cast<double>(j) * h;
    for (Eigen::Index k = 0; k < s.size(); ++k) {
      const double phase = s.frequency(k) * t;
      const double c = std::cos(phase), sn = std::sin(phase);
      for (Eigen::Index ch = 0; ch < channels; ++ch) {
        const cd x = s.coefficient(k, ch);
        y(j, ch) += x.real() * c - x.imag() * sn;
      }
    }
  }
  return y;
}

Eigen::MatrixXd SamplePhasor(const SpectralSeries& s, double t0, double h, Eigen::Index count) {
  constexpr Eigen::Index kResync = 256;
  const Eigen::Index n = s.size(), channels = s.coefficient.cols();
  Eigen::MatrixXd y(count, channels);
  Eigen::VectorXd zr(n), zi(n), rr(n), ri(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    rr(k) = std::cos(s.frequency(k) * h);
    ri(k) = std::sin(s.frequency(k) * h);
  }
  const Eigen::MatrixXd xr = s.coefficient.real(), xi = s.coefficient.imag();
  for (Eigen::Index j = 0; j < count; ++j) {
    if (j % kResync == 0) {
      const double t = t0 + static_cast<double>(j) * h;
      for (Eigen::Index k = 0; k < n; ++k) {
        zr(k) = std::cos(s.frequency(k) * t);
        zi(k) = std::sin(s.frequency(k) * t);
      }
    }
    for (Eigen::Index ch = 0; ch < channels; ++ch) {
      y(j, ch) = xr.col(ch).dot(zr) - xi.col(ch).dot(zi);
    }
    const Eigen::VectorXd next_r = zr.cwiseProduct(rr) - zi.cwiseProduct(ri);
    zi = zr.cwiseProduct(ri) + zi.cwiseProduct(rr);
    zr = next_r;
  }
  return y;
}

void SampleFft(const SpectralSeries& s, double t0, double h, Eigen::Index count,
               SpectralSamplingWorkspace& workspace, Eigen::MatrixXd& y) {
  const long m = FftSize(s, h);
  const Eigen::Index n = s.size(), channels = s.coefficient.cols();
  y.setZero(count, channels);
  if (count == 0 || n == 0) return;
  const double max_offset = s.offset.cwiseAbs().maxCoeff();
  // Blocks with |delta| * half length <= 1 keep the Taylor series short (<= 15 terms).
  Eigen::Index block = count;
  if (max_offset > 0) {
    const double max_block = 2.0 / (max_offset * h);
    if (max_block < static_cast<double>(count)) {
      block = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(max_block));
    }
  }
  Eigen::FFT<double>& fft = workspace.buffers().fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<cd>& spectrum = workspace.buffers().spectrum;
  std::vector<cd>& signal = workspace.buffers().signal;
  spectrum.resize(static_cast<size_t>(m));
  signal.resize(static_cast<size_t>(m));
  // Coefficients at t0: X e^{i w' t0}.
  SpectralSamplingWorkspace::Buffers& buffers = workspace.buffers();
  Eigen::MatrixXcd& base = buffers.base;
  base.resize(n, channels);
  for (Eigen::Index k = 0; k < n; ++k) {
    base.row(k) = s.coefficient.row(k) * std::polar(1.0, s.frequency(k) * t0);
  }
  Eigen::VectorXd& power = buffers.power;  // T_q
  Eigen::VectorXd& tau = buffers.tau;
  Eigen::VectorXd& previous = buffers.previous;  // T_{q-1}
  power.resize(block);
  tau.resize(block);
  previous.resize(block);
  for (Eigen::Index start = 0; start < count; start += block) {
    const Eigen::Index len = std::min(block, count - start);
    const double centre = static_cast<double>(start) + 0.5 * static_cast<double>(len - 1);
    const double half = std::max(0.5 * static_cast<double>(len - 1), 1e-300);
    // x_k = delta_k * half * h; Chebyshev order where the Jacobi–Anger remainder
    // 2 (x/2)^(q+1) / (q+1)! < 1e-12.
    const double x_max = max_offset * half * h;
    int order = 0;
    for (double term = x_max; term > 1e-12 && order < 40; term *= 0.5 * x_max / (order + 2)) {
      ++order;
    }
    Eigen::MatrixXcd& centred = buffers.centred;  // coefficients at the block centre
    Eigen::VectorXd& x = buffers.x;
    centred.resize(n, channels);
    x.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      centred.row(k) = base.row(k) * std::polar(1.0, s.offset(k) * centre * h);
      x(k) = s.offset(k) * half * h;
    }
    for (Eigen::Index j = 0; j < len; ++j) {
      tau(j) = (static_cast<double>(j + start) - centre) / half;
      power(j) = 1.0;  // T_0
      previous(j) = 0.0;
    }
    Eigen::MatrixXcd& coef = buffers.coef;
    Eigen::MatrixXd& bessel = buffers.bessel;
    coef.resize(n, channels);
    bessel.resize(order + 1, n);
    for (Eigen::Index k = 0; k < n; ++k) BesselSequence(std::abs(x(k)), order, bessel.col(k).data());
    for (int q = 0; q <= order; ++q) {
      // Order q of e^{i x tau} = sum_q eps_q i^q J_q(x) T_q(tau), J_q(-x) = (-1)^q J_q(x).
      const cd iq = q % 4 == 0 ? cd(1, 0) : q % 4 == 1 ? cd(0, 1) : q % 4 == 2 ? cd(-1, 0) : cd(0, -1);
      for (Eigen::Index k = 0; k < n; ++k) {
        const double sign = (x(k) < 0 && q % 2 == 1) ? -1.0 : 1.0;
        coef.row(k) = centred.row(k) * (iq * ((q == 0 ? 1.0 : 2.0) * sign * bessel(q, k)));
      }
      for (Eigen::Index c0 = 0; c0 < channels; c0 += 2) {
        const bool pair = c0 + 1 < channels;
        std::fill(spectrum.begin(), spectrum.end(), cd(0.0, 0.0));
        // Hermitian halves: Re ifft(F) = ifft(H) with H_b = F_b/2, H_{M-b} = conj(F_b)/2.
        for (Eigen::Index k = 0; k < n; ++k) {
          const long b = 2 * k + 1;
          const cd f1 = coef(k, c0);
          const cd f2 = pair ? coef(k, c0 + 1) : cd(0.0, 0.0);
          spectrum[b] += 0.5 * (f1 + cd(0.0, 1.0) * f2);
          spectrum[m - b] += 0.5 * (std::conj(f1) + cd(0.0, 1.0) * std::conj(f2));
        }
        fft.inv(signal, spectrum);
        // Periodic extension of the M-point result over the block, one period at a time.
        double* y1 = y.col(c0).data() + start;
        double* y2 = pair ? y.col(c0 + 1).data() + start : nullptr;
        const double* pw = power.data();
        Eigen::Index j = 0;
        long idx = static_cast<long>(start % m);
        while (j < len) {
          const Eigen::Index run = std::min<Eigen::Index>(len - j, m - idx);
          const cd* g = signal.data() + idx;
          if (pair) {
            for (Eigen::Index i = 0; i < run; ++i) {
              y1[j + i] += pw[j + i] * g[i].real();
              y2[j + i] += pw[j + i] * g[i].imag();
            }
          } else {
            for (Eigen::Index i = 0; i < run; ++i) y1[j + i] += pw[j + i] * g[i].real();
          }
          j += run;
          idx = 0;
        }
      }
      // Chebyshev recurrence T_{q+1} = 2 tau T_q - T_{q-1} (T_1 = tau).
      for (Eigen::Index j = 0; j < len; ++j) {
        const double next = q == 0 ? tau(j) : 2.0 * tau(j) * power(j) - previous(j);
        previous(j) = power(j);
        power(j) = next;
      }
    }
  }
}

}  // namespace

std::string ToString(SeriesSampling method) {
  switch (method) {
    case SeriesSampling::kAuto: return "auto";
    case SeriesSampling::kFft: return "fft";
    case SeriesSampling::kPhasor: return "phasor";
    case SeriesSampling::kDirect: return "direct";
  }
  return "unknown";
}

bool FftSamplingApplies(const SpectralSeries& series, double h) {
  const long m = FftSize(series, h);
  return m > 0 && m >= 4 * series.size() && SmoothSize(m);
}

SeriesSampling ChooseSampling(const SpectralSeries& series, double h) {
  return FftSamplingApplies(series, h) ? SeriesSampling::kFft : SeriesSampling::kPhasor;
}

SpectralSamplingWorkspace::SpectralSamplingWorkspace() : buffers_(std::make_unique<Buffers>()) {}
SpectralSamplingWorkspace::~SpectralSamplingWorkspace() = default;
SpectralSamplingWorkspace::SpectralSamplingWorkspace(SpectralSamplingWorkspace&&) noexcept = default;
SpectralSamplingWorkspace& SpectralSamplingWorkspace::operator=(SpectralSamplingWorkspace&&) noexcept =
    default;

void SampleSpectralSeries(const SpectralSeries& series, double t0, double h, Eigen::Index count,
                          SeriesSampling method, SpectralSamplingWorkspace& workspace,
                          Eigen::MatrixXd& out) {
  if (method == SeriesSampling::kAuto) method = ChooseSampling(series, h);
  switch (method) {
    case SeriesSampling::kFft:
      if (!FftSamplingApplies(series, h)) {
        throw std::invalid_argument("FFT sampling needs 4 pi / (dw h) to be an integer >= 4 N");
      }
      SampleFft(series, t0, h, count, workspace, out);
      return;
    case SeriesSampling::kPhasor:
      out = SamplePhasor(series, t0, h, count);
      return;
    default:
      out = SampleDirect(series, t0, h, count);
      return;
  }
}

Eigen::MatrixXd SampleSpectralSeries(const SpectralSeries& series, double t0, double h,
                                     Eigen::Index count, SeriesSampling method) {
  SpectralSamplingWorkspace workspace;
  Eigen::MatrixXd out;
  SampleSpectralSeries(series, t0, h, count, method, workspace, out);
  return out;
}

}  // namespace halfcar
