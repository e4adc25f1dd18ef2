#include "road/spectral_series.h"

#include <cmath>
#include <complex>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <fftw3.h>

namespace halfcar {

// An unnormalized M-point inverse DFT, y_j = sum_b F_b e^{+2 pi i b j / M}, by FFTW (about 3x
// Eigen's kissfft at the M = 40000 of the default road, where it was 40 % of a realization).
// The buffers come from fftw_malloc, so every plan sees the same alignment and picks the same
// codelets: the bits do not depend on where the allocator happened to put an array. FFTW's
// planner is not thread-safe; planning (FFTW_ESTIMATE: no timing, so deterministic) is
// serialized, execution is not.
namespace {

std::mutex& FftwPlannerMutex() {
  static std::mutex planner;  // guards every fftw_plan_* and fftw_destroy_plan
  return planner;
}

class InverseFft {
 public:
  InverseFft() = default;
  InverseFft(const InverseFft&) = delete;
  InverseFft& operator=(const InverseFft&) = delete;
  ~InverseFft() { Release(); }

  // Spectrum and signal of size m, planned on first use of that size.
  void Resize(long m) {
    if (m == size_) return;
    Release();
    spectrum_ = fftw_alloc_complex(static_cast<size_t>(m));
    signal_ = fftw_alloc_complex(static_cast<size_t>(m));
    if (spectrum_ == nullptr || signal_ == nullptr) throw std::bad_alloc();
    std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    plan_ = fftw_plan_dft_1d(static_cast<int>(m), spectrum_, signal_, FFTW_BACKWARD, FFTW_ESTIMATE);
    if (plan_ == nullptr) throw std::runtime_error("FFTW could not plan an inverse DFT");
    size_ = m;
  }
  std::complex<double>* spectrum() { return reinterpret_cast<std::complex<double>*>(spectrum_); }
  // Output buffer k (k = 0, 1, ...; kept between calls): every buffer comes from fftw_malloc,
  // so all share the planned arrays' alignment, as fftw_execute_dft requires.
  const std::complex<double>* signal(size_t k) const {
    return reinterpret_cast<const std::complex<double>*>(signals_[k]);
  }
  void Reserve(size_t buffers) {
    while (signals_.size() < buffers) {
      signals_.push_back(fftw_alloc_complex(static_cast<size_t>(size_)));
      if (signals_.back() == nullptr) throw std::bad_alloc();
    }
  }
  // The transform of spectrum() into signal buffer k.
  void Execute(size_t k) { fftw_execute_dft(plan_, spectrum_, signals_[k]); }

 private:
  void Release() {
    if (plan_ != nullptr) {
      std::lock_guard<std::mutex> lock(FftwPlannerMutex());
      fftw_destroy_plan(plan_);
    }
    fftw_free(spectrum_);
    fftw_free(signal_);
    for (fftw_complex* buffer : signals_) fftw_free(buffer);
    signals_.clear();
    plan_ = nullptr;
    spectrum_ = signal_ = nullptr;
    size_ = 0;
  }
  fftw_plan plan_ = nullptr;
  fftw_complex* spectrum_ = nullptr;
  fftw_complex* signal_ = nullptr;  // the planned output array
  std::vector<fftw_complex*> signals_;
  long size_ = 0;
};

}  // namespace

struct SpectralSamplingWorkspace::Buffers {
  InverseFft fft;  // M-point transform
  Eigen::MatrixXcd base, centred, coef;                  // N x channels coefficients
  Eigen::MatrixXd bessel;                                // (order + 1) x N
  Eigen::VectorXd x, tau;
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

// y(j) = sum_q T_q(tau_j) g_q(idx + j) for L consecutive samples, the Chebyshev polynomials
// by T_{q+1} = 2 tau T_q - T_{q-1} (T_0 = 1, T_1 = tau), real parts into y1 and imaginary
// parts into y2 (when not null). Written as 0 + sum, the value the record's zeros plus the
// sum had (a -0 sum stays +0).
template <int L>
void SumOrders(const InverseFft& fft, Eigen::Index pairs, Eigen::Index pair, int order, long idx,
               const double* tau, double* y1, double* y2) {
  double t_q[L], t_previous[L], sum1[L], sum2[L];
  for (int l = 0; l < L; ++l) {
    t_q[l] = 1.0;
    t_previous[l] = 0.0;
    sum1[l] = 0.0;
    sum2[l] = 0.0;
  }
  for (int q = 0; q <= order; ++q) {
    const cd* g = fft.signal(static_cast<size_t>(q * pairs + pair)) + idx;
    for (int l = 0; l < L; ++l) {
      sum1[l] += t_q[l] * g[l].real();
      sum2[l] += t_q[l] * g[l].imag();
      const double next = q == 0 ? tau[l] : 2.0 * tau[l] * t_q[l] - t_previous[l];
      t_previous[l] = t_q[l];
      t_q[l] = next;
    }
  }
  for (int l = 0; l < L; ++l) y1[l] = 0.0 + sum1[l];
  if (y2 != nullptr) {
    for (int l = 0; l < L; ++l) y2[l] = 0.0 + sum2[l];
  }
}

void SampleFft(const SpectralSeries& s, double t0, double h, Eigen::Index count,
               SpectralSamplingWorkspace& workspace, Eigen::MatrixXd& y) {
  const long m = FftSize(s, h);
  const Eigen::Index n = s.size(), channels = s.coefficient.cols();
  y.resize(count, channels);  // every sample is written below (SumOrders)
  if (count == 0 || n == 0) {
    y.setZero();
    return;
  }
  const double max_offset = s.offset.cwiseAbs().maxCoeff();
  // Blocks with |delta| * half length <= 1 keep the Jacobi–Anger series short (about 11 terms for 100 s).
  Eigen::Index block = count;
  if (max_offset > 0) {
    const double max_block = 2.0 / (max_offset * h);
    if (max_block < static_cast<double>(count)) {
      block = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(max_block));
    }
  }
  InverseFft& fft = workspace.buffers().fft;
  fft.Resize(m);
  cd* spectrum = fft.spectrum();
  // Coefficients at t0: X e^{i w' t0}.
  SpectralSamplingWorkspace::Buffers& buffers = workspace.buffers();
  Eigen::MatrixXcd& base = buffers.base;
  base.resize(n, channels);
  for (Eigen::Index k = 0; k < n; ++k) {
    base.row(k) = s.coefficient.row(k) * std::polar(1.0, s.frequency(k) * t0);
  }
  Eigen::VectorXd& tau = buffers.tau;
  tau.resize(block);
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
    }
    Eigen::MatrixXcd& coef = buffers.coef;
    Eigen::MatrixXd& bessel = buffers.bessel;
    coef.resize(n, channels);
    bessel.resize(order + 1, n);
    for (Eigen::Index k = 0; k < n; ++k) BesselSequence(std::abs(x(k)), order, bessel.col(k).data());
    // Every order's transforms first, then one pass over the block's samples summing the
    // orders there: y_c(j) = sum_q T_q(tau_j) g_q(j mod M). Accumulating each order over the
    // whole record in turn streamed the record through memory order + 1 times (it was most
    // of the sampling time); the sum over q runs in the same order, so the bits are the same.
    const Eigen::Index pairs = (channels + 1) / 2;
    fft.Reserve(static_cast<size_t>((order + 1) * pairs));
    for (int q = 0; q <= order; ++q) {
      // Order q of e^{i x tau} = sum_q eps_q i^q J_q(x) T_q(tau), J_q(-x) = (-1)^q J_q(x).
      const cd iq = q % 4 == 0 ? cd(1, 0) : q % 4 == 1 ? cd(0, 1) : q % 4 == 2 ? cd(-1, 0) : cd(0, -1);
      for (Eigen::Index k = 0; k < n; ++k) {
        const double sign = (x(k) < 0 && q % 2 == 1) ? -1.0 : 1.0;
        coef.row(k) = centred.row(k) * (iq * ((q == 0 ? 1.0 : 2.0) * sign * bessel(q, k)));
      }
      for (Eigen::Index pair = 0; pair < pairs; ++pair) {
        const Eigen::Index c0 = 2 * pair;
        const bool both = c0 + 1 < channels;
        std::fill(spectrum, spectrum + m, cd(0.0, 0.0));
        // Hermitian halves: Re ifft(F) = ifft(H) with H_b = F_b/2, H_{M-b} = conj(F_b)/2.
        for (Eigen::Index k = 0; k < n; ++k) {
          const long b = 2 * k + 1;
          const cd f1 = coef(k, c0);
          const cd f2 = both ? coef(k, c0 + 1) : cd(0.0, 0.0);
          spectrum[b] += 0.5 * (f1 + cd(0.0, 1.0) * f2);
          spectrum[m - b] += 0.5 * (std::conj(f1) + cd(0.0, 1.0) * std::conj(f2));
        }
        fft.Execute(static_cast<size_t>(q * pairs + pair));
      }
    }
    // The periodic extension of the M-point results over the block, with the Chebyshev
    // recurrence T_{q+1} = 2 tau T_q - T_{q-1} (T_0 = 1, T_1 = tau) carried along each sample.
    // In runs of samples that do not wrap around M, four samples at a time in registers
    // (independent lanes the compiler vectorizes); each sample's sum over q runs in the same
    // order whatever its lane.
    for (Eigen::Index pair = 0; pair < pairs; ++pair) {
      const Eigen::Index c0 = 2 * pair;
      const bool both = c0 + 1 < channels;
      double* y1 = y.col(c0).data() + start;
      double* y2 = both ? y.col(c0 + 1).data() + start : nullptr;
      for (Eigen::Index j0 = 0; j0 < len;) {
        const long idx = static_cast<long>((start + j0) % m);
        const Eigen::Index run = std::min<Eigen::Index>(len - j0, m - idx);
        Eigen::Index i = 0;
        for (; i + 4 <= run; i += 4) {
          SumOrders<4>(fft, pairs, pair, order, idx + i, tau.data() + j0 + i, y1 + j0 + i,
                       both ? y2 + j0 + i : nullptr);
        }
        for (; i < run; ++i) {
          SumOrders<1>(fft, pairs, pair, order, idx + i, tau.data() + j0 + i, y1 + j0 + i,
                       both ? y2 + j0 + i : nullptr);
        }
        j0 += run;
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
