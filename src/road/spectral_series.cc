#include "road/spectral_series.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "numerics/lanes.h"

namespace halfcar {

// An unnormalized M-point inverse DFT, y_j = sum_b F_b e^{+2 pi i b j / M}, by FFTW (about 3x
// Eigen's kissfft at the M = 40000 of the default road, where kissfft would be 40 % of a
// realization).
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
  InverseFft fft;  // M/2-point transform (M even), else M-point
  std::vector<std::complex<double>> twiddle;  // e^{2 pi i j / M}, j < M/2, for M = twiddle_m
  long twiddle_m = 0;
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

// Y(j) = sum_q T_q(tau_j) g_q(idx + j) for consecutive samples, the Chebyshev polynomials by
// T_{q+1} = 2 tau T_q - T_{q-1} (T_0 = 1, T_1 = tau), into re and im. SumOrdersLanes: four
// samples, two to a Lanes with their real and imaginary parts side by side as g holds them
// (tau and T_q repeated in each pair of lanes); SumOrdersOne: one sample. The same operations
// in the same order either way. Four samples, not eight: with two pairs, eight samples' sums,
// Chebyshev values and their factors need about 20 vector registers of AVX2's 16, and the
// spills to the stack made a realization's inputs 12 % slower (bench/simulate_bench
// BM_InputsOnly100s, 6.4-7.1 against 7.2-7.8 ms in alternating runs, 2026-12-17).
constexpr int kSumVectors = 2;                 // Lanes per pair in SumOrdersLanes
constexpr int kSumSamples = 2 * kSumVectors;   // samples per call
template <int kPairs>
HALFCAR_LANES_INLINE void SumOrdersLanes(const InverseFft& fft, Eigen::Index pairs,
                                         Eigen::Index pair, int order, long idx,
                                         const double* tau, double (*re)[kSumSamples],
                                         double (*im)[kSumSamples]) {
  // Pairs p = pair .. pair + kPairs - 1 share the Chebyshev values of the same samples.
  constexpr int kVectors = kSumVectors;
  Lanes t_q[kVectors], t_previous[kVectors], sum[kPairs][kVectors], tau2[kVectors], two_tau[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    t_q[v] = Broadcast(1.0);
    t_previous[v] = Broadcast(0.0);
    for (int p = 0; p < kPairs; ++p) sum[p][v] = Broadcast(0.0);
    tau2[v] = Lanes{tau[2 * v], tau[2 * v], tau[2 * v + 1], tau[2 * v + 1]};
    two_tau[v] = 2.0 * tau2[v];
  }
  for (int q = 0; q <= order; ++q) {
    const double* g[kPairs];
    for (int p = 0; p < kPairs; ++p) {
      g[p] = reinterpret_cast<const double*>(fft.signal(static_cast<size_t>(q * pairs + pair + p)) + idx);
    }
    for (int v = 0; v < kVectors; ++v) {
      for (int p = 0; p < kPairs; ++p) {
        Lanes gv;
        std::memcpy(&gv, g[p] + 4 * v, sizeof gv);
        sum[p][v] += t_q[v] * gv;
      }
      const Lanes next = q == 0 ? tau2[v] : two_tau[v] * t_q[v] - t_previous[v];
      t_previous[v] = t_q[v];
      t_q[v] = next;
    }
  }
  for (int p = 0; p < kPairs; ++p) {
    for (int l = 0; l < 2 * kVectors; ++l) {
      re[p][l] = sum[p][l / 2][2 * (l % 2)];
      im[p][l] = sum[p][l / 2][2 * (l % 2) + 1];
    }
  }
}

HALFCAR_LANES_INLINE void SumOrdersOne(const InverseFft& fft, Eigen::Index pairs,
                                       Eigen::Index pair, int order, long idx, double tau,
                                       double* re, double* im) {
  double t_q = 1.0, t_previous = 0.0, sum1 = 0.0, sum2 = 0.0;
  for (int q = 0; q <= order; ++q) {
    const cd g = fft.signal(static_cast<size_t>(q * pairs + pair))[idx];
    sum1 += t_q * g.real();
    sum2 += t_q * g.imag();
    const double next = q == 0 ? tau : (2.0 * tau) * t_q - t_previous;
    t_previous = t_q;
    t_q = next;
  }
  *re = sum1;
  *im = sum2;
}

// What SumBlock reads and writes: the periodic extension of the transforms over one block,
// channel pair by channel pair.
struct BlockSum {
  const InverseFft* fft;
  long m;                // DFT size M: y has period M
  const cd* twiddle;     // e^{2 pi i j / M}, j < M/2, when the transforms have M/2 points
  Eigen::Index pairs, channels, start, len;
  int order;
  const double* tau;
  Eigen::MatrixXd* y;
};

// The Chebyshev recurrence carried along each sample, kSumSamples at a time (Lanes) in runs
// of consecutive transform indices; each sample's sum over q runs in the same order whatever
// its position. A record longer than M reads each transform once per period: the samples are
// visited chunk of the period by chunk, every period's samples of a chunk in turn, so that the
// chunk's (order + 1) transforms stay in cache (the whole set, 7.5 MB at the default road,
// does not, and streaming it once per period made this memory-bound). With M/2-point
// transforms, y at index i < M/2 is w^i Y(i) and at i + M/2 it is -w^i Y(i).
HALFCAR_LANES_INLINE void SumBlock(const BlockSum& b) {
  constexpr long kChunk = 1024;  // (order + 1) x 2 x 16 kB: within the L2 cache for order <= 14
  const long half = b.twiddle ? b.m / 2 : b.m;  // transform size
  const long s0 = static_cast<long>(b.start % b.m);
  double re[2][kSumSamples], im[2][kSumSamples];
  // Written as 0 + value: the record's zeros plus the sum (a -0 stays +0).
  auto store = [&](Eigen::Index pair, long j, long k, double sign, const double* r,
                   const double* i, long n) {
    const Eigen::Index c0 = 2 * pair;
    double* y1 = b.y->col(c0).data() + b.start;
    double* y2 = c0 + 1 < b.channels ? b.y->col(c0 + 1).data() + b.start : nullptr;
    for (long l = 0; l < n; ++l) {
      double yr = r[l], yi = i[l];
      if (b.twiddle) {
        const cd w = b.twiddle[k + l];
        const double wr = sign * w.real(), wi = sign * w.imag();
        yr = r[l] * wr - i[l] * wi;
        yi = r[l] * wi + i[l] * wr;
      }
      y1[j + l] = 0.0 + yr;
      if (y2) y2[j + l] = 0.0 + yi;
    }
  };
  // Two channel pairs at a time where there are two (four channels: the simulation's inputs).
  for (Eigen::Index pair = 0; pair < b.pairs;) {
    const int group = b.pairs - pair >= 2 ? 2 : 1;
    for (long i0 = 0; i0 < b.m;) {
      // Chunks end at M/2 too, so that each reads one run of transform indices.
      const long i1 = std::min(i0 + kChunk, i0 < half ? half : b.m);
      const double sign = i0 < half ? 1.0 : -1.0;
      const long k0 = i0 < half ? i0 : i0 - half;  // transform index of i0
      // Block sample j has index (s0 + j) mod M: in [i0, i1) for j in [base + i0, base + i1)
      // with base = p M - s0, p = 0, 1, ...
      for (long base = -s0; base < static_cast<long>(b.len); base += b.m) {
        const long j_lo = std::max(base + i0, 0L), j_hi = std::min<long>(base + i1, b.len);
        const long k = k0 + (j_lo - base - i0);
        long i = 0;
        for (; j_lo + i + kSumSamples <= j_hi; i += kSumSamples) {
          if (group == 2) {
            SumOrdersLanes<2>(*b.fft, b.pairs, pair, b.order, k + i, b.tau + j_lo + i, re, im);
          } else {
            SumOrdersLanes<1>(*b.fft, b.pairs, pair, b.order, k + i, b.tau + j_lo + i, re, im);
          }
          for (int p = 0; p < group; ++p) store(pair + p, j_lo + i, k + i, sign, re[p], im[p], kSumSamples);
        }
        for (; j_lo + i < j_hi; ++i) {
          for (int p = 0; p < group; ++p) {
            SumOrdersOne(*b.fft, b.pairs, pair + p, b.order, k + i, b.tau[j_lo + i], re[p], im[p]);
            store(pair + p, j_lo + i, k + i, sign, re[p], im[p], 1);
          }
        }
      }
      i0 = i1;
    }
    pair += group;
  }
}

HALFCAR_LANE_KERNEL(SumBlockOfTerms, const BlockSum, SumBlock)

void SampleFft(const SpectralSeries& s, double t0, double h, Eigen::Index count,
               SpectralSamplingWorkspace& workspace, Eigen::MatrixXd& y) {
  const long m = FftSize(s, h);
  const Eigen::Index n = s.size(), channels = s.coefficient.cols();
  y.resize(count, channels);  // every sample is written below (SumBlock)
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
  // Only odd bins b = 2k + 1 are nonzero, so for even M the M-point inverse DFT is
  // y_i = w^i Y_(i mod M/2) with Y the M/2-point inverse DFT of F_(2k+1), w^i = e^(2 pi i i / M),
  // and w^(i + M/2) = -w^i: half the transform's work and memory.
  const bool folded = m % 2 == 0;
  const long size = folded ? m / 2 : m;
  SpectralSamplingWorkspace::Buffers& buffers = workspace.buffers();
  InverseFft& fft = buffers.fft;
  fft.Resize(size);
  cd* spectrum = fft.spectrum();
  if (folded && buffers.twiddle_m != m) {
    buffers.twiddle.resize(static_cast<size_t>(size));
    for (long i = 0; i < size; ++i) {
      buffers.twiddle[static_cast<size_t>(i)] = std::polar(1.0, 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(m));
    }
    buffers.twiddle_m = m;
  }
  // Coefficients at t0: X e^{i w' t0}.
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
        std::fill(spectrum, spectrum + size, cd(0.0, 0.0));
        // Hermitian halves: Re ifft(F) = ifft(H) with H_b = F_b/2, H_{M-b} = conj(F_b)/2; the
        // odd bin b = 2k + 1 is bin k of the M/2-point transform.
        for (Eigen::Index k = 0; k < n; ++k) {
          const long b = 2 * k + 1;
          const cd f1 = coef(k, c0);
          const cd f2 = both ? coef(k, c0 + 1) : cd(0.0, 0.0);
          spectrum[folded ? k : b] += 0.5 * (f1 + cd(0.0, 1.0) * f2);
          spectrum[folded ? size - 1 - k : m - b] += 0.5 * (std::conj(f1) + cd(0.0, 1.0) * std::conj(f2));
        }
        fft.Execute(static_cast<size_t>(q * pairs + pair));
      }
    }
    const BlockSum sum{&fft, m, folded ? buffers.twiddle.data() : nullptr, pairs, channels, start, len,
                       order, tau.data(), &y};
    SumBlockOfTerms(sum);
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
