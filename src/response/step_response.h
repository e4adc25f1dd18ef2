#pragma once
// Integral-square response of the preview-controlled linear system to a unit road step
// (docs/method.md §4). By the Thompson–Davis equivalence, for a road whose velocity is white
// with two-sided PSD c V, E[o o'] = 2 pi c V * integral_0^inf o(t) o(t)' dt with o the
// response to a unit step in road height.
//
// The closed loop is x' = Ac x - N r, with the preview signal
//   r(t) = sum over previewed wheels i with t < T_i of  e^{Ac' (T_i - t)} S d_i,
// and x jumps by d_i when wheel i meets the step at T_i (t = 0 is when the preview sensor
// first sees it). Control u = -R^-1 G' (S x + r).
#include <complex>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "numerics/modal_decomposition.h"

namespace halfcar {

struct PreviewClosedLoop {
  Eigen::MatrixXd Ac;  // n x n, A - N S, Hurwitz
  Eigen::MatrixXd N;   // n x n, G R^-1 G' (zero for a passive system)
  Eigen::MatrixXd S;   // n x n, Riccati solution (zero for a passive system)
};

struct RoadStepHit {
  double time = 0;         // [s] T_i >= 0, when wheel i meets the step
  Eigen::VectorXd jump;    // d_i, n: state jump at T_i
  bool previewed = false;  // whether the controller knows this hit from t = 0
};

// Output o = Ox x + Or r (Ox, Or: p x n). Returns the p x p matrix
// integral_0^inf o o' dt, hits sorted by time or not.
//
// Spectral (modal) method: Ac = V diag(lambda) V^-1. On every interval between hits the
// modal state is a sum of terms e^{lambda_k (t - t_a)} and e^{lambda_m (t_b - t)}, both
// decaying over the interval, and all integrals are exponential divided differences
// evaluated with expm1, so no anti-stable propagation occurs however long the preview.
Eigen::MatrixXd SpectralStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or);

// The same method projected onto the outputs from the start: each interval's modal
// coefficients are mapped to the p outputs before they are integrated, which costs p n^2 per
// interval instead of the n^3 of the n x n modal accumulators below. For a few outputs of a
// large system (the closed loop with weighting filters appended), with its decomposition
// `modes` already known (not checked against loop.Ac).
Eigen::MatrixXd ProjectedSpectralGramian(const PreviewClosedLoop& loop,
                                         std::vector<RoadStepHit> hits,
                                         const ModalDecomposition& modes,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Or);

// The same method split in two: the modal decomposition and per-interval coefficients
// (independent of the outputs) are computed once, then Gramians of any output map are cheap
// projections. The fixed point needs only the stroke statistics on each iteration and the
// full output set once.
class SpectralStepResponse {
 public:
  SpectralStepResponse(const PreviewClosedLoop& loop, const std::vector<RoadStepHit>& hits);
  // With the decomposition of loop.Ac already known (it is not checked against loop.Ac).
  SpectralStepResponse(const PreviewClosedLoop& loop, const std::vector<RoadStepHit>& hits,
                       ModalDecomposition modes);
  ~SpectralStepResponse();
  SpectralStepResponse(SpectralStepResponse&&) noexcept;
  SpectralStepResponse& operator=(SpectralStepResponse&&) noexcept;

  Eigen::MatrixXd Gramian(const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                          const Eigen::Ref<const Eigen::MatrixXd>& Or) const;
  // Closed-loop eigenvalues (by-product of the decomposition).
  const Eigen::VectorXcd& eigenvalues() const;
  // The decomposition Ac = V diag(lambda) V^-1 itself (the fixed point reuses it to warm
  // start the next Riccati solve).
  const ModalDecomposition& modes() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Cross-check route: Van Loan block exponentials of the composite system
// [x; r]' = [[Ac, -N], [0, -Ac']] [x; r] over the preview window, plus a Lyapunov solve for
// the tail. Accurate only while |lambda|max * max T_i is moderate (the composite system is
// anti-stable in r); used in tests where it is well conditioned.
Eigen::MatrixXd VanLoanStepResponseGramian(const PreviewClosedLoop& loop,
                                           const std::vector<RoadStepHit>& hits,
                                           const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                           const Eigen::Ref<const Eigen::MatrixXd>& Or);

// Cross-check route valid everywhere: (1/2pi) integral over the real line of
// O_hat(omega) O_hat(omega)^H, the Fourier transform of the step response, with the preview
// window entering as (Ac' + i w I)^-1 (e^{(Ac' + i w I) T_i} - I) S d_i. Numerical quadrature
// up to `max_frequency` [rad/s] plus the analytic 1/omega^2 tail of the jumps.
// With `row_weights` (omega -> one complex factor per output row, e.g. a frequency
// weighting W(i omega)) each row of O_hat is multiplied by its factor; the tail is then left
// out, so the weights must make it negligible beyond max_frequency.
using RowWeights = std::function<Eigen::VectorXcd(double omega)>;
Eigen::MatrixXd FrequencyDomainStepResponseGramian(const PreviewClosedLoop& loop,
                                                   const std::vector<RoadStepHit>& hits,
                                                   const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                                   const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                                   double max_frequency = 2e4,
                                                   const RowWeights& row_weights = {});

namespace internal {
// (e^y - 1) / y for complex y, accurate near y = 0.
std::complex<double> Phi1(std::complex<double> y);
// integral_0^tau e^{a s} e^{b (tau - s)} ds, for Re a, Re b <= 0 (no overflow, no cancellation).
std::complex<double> ExpDividedDifference(std::complex<double> a, std::complex<double> b,
                                          double tau);
}  // namespace internal

}  // namespace halfcar
