#pragma once
// Sampling of a sum of cosines on a uniform time grid,
//   y_c(t) = Re sum_k X(k, c) e^{i w'_k t},   w'_k = (k - 1/2) dw + delta_k,  k = 1..N,
// the form of the spectral representation of a random road (paper eq. 41) and of every signal
// linear in it (road velocity, delayed rear input, preview feedforward). Direct evaluation
// costs N cosines per sample (1000 per sample for the paper's road), so two faster routes:
//
// FFT route: on the grid t_j = t0 + j h the nominal phasors e^{i (k - 1/2) dw j h} are the
// odd bins 2k - 1 of a DFT of size M = 4 pi / (dw h) when M is an integer (the nominal series
// is periodic with period 4 pi / dw). The jitter factor is expanded around the centre t_c of
// blocks short enough that x = |delta_k| * half_block <= 1 (Jacobi–Anger, tau in [-1, 1]):
//   e^{i x tau} = sum_q eps_q i^q J_q(x) T_q(tau),   eps_0 = 1, eps_q = 2,
// truncated where the remainder 2 (x/2)^(q+1)/(q+1)! is below 1e-12 (about 11 terms for a
// 100 s record with the paper's jitter, against 14 for a Taylor series); each term is one
// inverse FFT, two real channels packed into one complex transform.
// Phasor route (any grid): e^{i w'_k t_j} advanced by one complex multiply per frequency and
// sample, re-synchronized with exact cos/sin every 256 samples to stop round-off drift.
#include <memory>
#include <string>

#include <Eigen/Core>

namespace halfcar {

struct SpectralSeries {
  double spacing = 0;             // [rad/s] dw of the nominal grid (k - 1/2) dw
  Eigen::VectorXd offset;         // [rad/s] N, delta_k = w'_k - (k - 1/2) dw
  Eigen::MatrixXcd coefficient;   // N x channels, X(k, c)

  Eigen::Index size() const { return offset.size(); }
  double frequency(Eigen::Index k) const { return (k + 0.5) * spacing + offset(k); }  // k 0-based
};

enum class SeriesSampling { kAuto, kFft, kPhasor, kDirect };

std::string ToString(SeriesSampling method);

// Whether the FFT route applies to grid spacing `h` [s]: M = 4 pi / (dw h) integral within
// 1e-9, M >= 4 N (the packed spectra must not overlap) and M free of prime factors above 7
// (the FFT library is fast only for those).
bool FftSamplingApplies(const SpectralSeries& series, double h);

// The route kAuto picks for `series` at spacing h: kFft when it applies, else kPhasor.
SeriesSampling ChooseSampling(const SpectralSeries& series, double h);

// What the FFT route keeps between calls on one thread: the FFT plans and the spectrum and
// signal buffers. A Monte Carlo worker samples a record of the same size per realization;
// reusing these (and the output matrix) spares the allocator a few MB per realization.
class SpectralSamplingWorkspace {
 public:
  SpectralSamplingWorkspace();
  ~SpectralSamplingWorkspace();
  SpectralSamplingWorkspace(SpectralSamplingWorkspace&&) noexcept;
  SpectralSamplingWorkspace& operator=(SpectralSamplingWorkspace&&) noexcept;

  struct Buffers;  // FFT plans, spectrum and signal (spectral_series.cc)
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// Samples y_c(t0 + j h), j = 0..count-1, into `out` (count x channels, reusing its storage
// when the size is unchanged). Throws std::invalid_argument for kFft when FftSamplingApplies
// is false.
void SampleSpectralSeries(const SpectralSeries& series, double t0, double h, Eigen::Index count,
                          SeriesSampling method, SpectralSamplingWorkspace& workspace,
                          Eigen::MatrixXd& out);

// The same into a new matrix, with a workspace of its own.
Eigen::MatrixXd SampleSpectralSeries(const SpectralSeries& series, double t0, double h,
                                     Eigen::Index count,
                                     SeriesSampling method = SeriesSampling::kAuto);

}  // namespace halfcar
