#pragma once
// The first-order change of the spectral step-response Gramians (step_response.h) along
// changes of the closed loop (Ac, N, S) and of the hit times. Everything the spectral route
// computes is an explicit function of the closed loop's modes (lambda, V, U), of S d_i and of
// the interval lengths; this differentiates those formulas: the modes by
// DifferentiateModes, the exponential divided differences in closed form (stable near
// coinciding exponents through phi1(y) = (e^y - 1)/y and its derivative), the products by
// the product rule. Forward mode: one pass per direction gives that direction's change of
// the three modal Gramians; their projections onto outputs are linear, so a combination of
// directions (the implicit-function step of the fixed point) is projected once.
//
// The adjoint (reverse) mode of the same derivative, SpectralGramianAdjoint: one pass for a
// set of seeds Gbar_k gives the gradient of each J_k = sum_ab (Gbar_k)_ab G_ab with respect to
// the closed loop (Ac, N, S, hit times) and the output maps, which any direction then only
// contracts (Contract). It differentiates the projected route (ProjectedSpectralGramian), whose
// intervals it records, backwards through the intervals; the work that does not depend on the
// seed (the interval integrals' partials and their products with the output coefficients) is
// done once for all of them. Cheaper than the forward mode when the seeds (the outputs a study
// reads) are fewer than the directions, and the route of the weighted outputs
// (filtered_response.h), whose three rows of 32 states make a forward pass per direction dear.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "numerics/modal_decomposition.h"
#include "response/step_response.h"

namespace halfcar {

namespace internal {
// What ProjectedSpectralGramian computed on its way, kept for the adjoint
// (ProjectedGramianAdjoint). Hits are in time order, the unpreviewed ones first where times
// are equal; a previewed hit at t = 0 ends an interval of zero length (whose length can still
// change: the one-sided derivative at P_d = 0, as in StepResponseTangent), recorded although
// it adds nothing to the value.
struct ProjectedGramianRecord {
  std::vector<std::size_t> order;         // position k holds the caller's hits[order[k]]
  std::vector<double> time;               // T_k
  std::vector<char> previewed;
  std::vector<Eigen::VectorXcd> beta;     // V' S d_k (previewed hits; empty otherwise)
  std::vector<Eigen::VectorXcd> jump;     // U d_k
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd OxV, OrU, MI;          // Ox V, Or U', (U N U')_km / (lambda_k + lambda_m)
  std::size_t jumps_at_start = 0;         // hits applied at t = 0 before any interval
  struct Interval {
    std::size_t end = 0;                  // the interval ends at hit `end`, at t_b = T_end
    double t_a = 0, t_b = 0;
    Eigen::VectorXcd pb, e, c;            // preview coefficients, e^{lambda tau}, free part
    Eigen::MatrixXcd F, B, Wff, Wfb;      // o(s) = F e^{Lambda s} 1 + B e^{Lambda (tau - s)} 1
  };
  std::vector<Interval> intervals;
  Eigen::VectorXcd q_tail;                // modal state after the last hit
};
// ProjectedSpectralGramian, filling `record` (if given) without changing a bit of the value.
Eigen::MatrixXd RecordedProjectedSpectralGramian(const PreviewClosedLoop& loop,
                                                 std::vector<RoadStepHit> hits,
                                                 const ModalDecomposition& modes,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                                 ProjectedGramianRecord* record);

}  // namespace internal

// The state Gramians of the step response: integrals of x x', x r' and r r'. An output
// o = Ox x + Or r has integral o o' = Ox Pxx Ox' + Ox Pxr Or' + (Ox Pxr Or')' + Or Prr Or'.
struct StepResponseGramians {
  Eigen::MatrixXd Pxx, Pxr, Prr;
};

// One direction: the change of the closed loop and of each hit's time (hits' jumps are
// constant).
struct ClosedLoopTangent {
  Eigen::MatrixXd dAc, dN, dS;
  std::vector<double> dtime;  // one per hit, in the order of `hits`
};

class StepResponseTangent {
 public:
  // `modes` is the modal decomposition of loop.Ac. A hit at time 0 that is marked previewed
  // is treated as the limit of a previewed hit at a vanishing time: the value is that of the
  // unpreviewed hit, the derivative along dtime > 0 the one-sided one (derivatives with
  // respect to the preview distance at P_d = 0).
  // With `state_only` only Pxx and its changes are formed (all a fixed-point Jacobian needs);
  // Combined then leaves Pxr and Prr empty.
  StepResponseTangent(const PreviewClosedLoop& loop, const ModalDecomposition& modes,
                      const std::vector<RoadStepHit>& hits,
                      const std::vector<ClosedLoopTangent>& directions, bool state_only = false);
  ~StepResponseTangent();
  StepResponseTangent(StepResponseTangent&&) noexcept;
  StepResponseTangent& operator=(StepResponseTangent&&) noexcept;

  int directions() const;
  // The Gramians' values (as the spectral route gives them, to round-off).
  const StepResponseGramians& value() const;
  // O dPxx O' along direction k, for outputs O (m x n) of the state alone (no r part).
  Eigen::MatrixXd StateOutputTangent(int k, const Eigen::Ref<const Eigen::MatrixXd>& O) const;
  // The Gramians' change along the combination sum_k weights[k] direction_k.
  StepResponseGramians Combined(const Eigen::Ref<const Eigen::VectorXd>& weights) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The adjoint of the projected spectral route: for seeds Gbar (p x p, symmetric), the gradient
// of J = sum_ab Gbar_ab G_ab, G = ProjectedSpectralGramian(...), with respect to the route's
// modal inputs, as the bars of the inner product <bar, d> = Re sum conj(bar) d (so that
// dJ = <lambda bar, d lambda> + <OxV bar, d OxV> + ... for any change of the inputs):
// lambda, OxV = Ox V, OrU = Or U', M = U N U', per hit beta = V' S d and jump = U d, and the
// hit times. Only the first `moving` modes may change their eigenvalue or carry preview
// coefficients (all of them for the closed loop; the closed loop's of an augmented system
// whose appended modes are constant): lambda bar is zero beyond them, and so are the columns
// of M bar and OrU bar.
struct ModalGramianGradient {
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd OxV, OrU, M;
  std::vector<Eigen::VectorXcd> beta, jump;  // per hit, in the caller's order
  std::vector<double> time;
};
std::vector<ModalGramianGradient> ProjectedGramianAdjoint(
    const internal::ProjectedGramianRecord& record, const std::vector<Eigen::MatrixXd>& seeds,
    Eigen::Index moving);

// The same gradient carried to the closed loop's modes and output maps: lambda, V, U (as
// independent inputs; ModesAdjoint accounts for U = V^-1), M = U N U', beta_i = V' S d_i and
// u_i = U d_i, the hit times, and the real output maps (Ox, Or) the route projected onto.
struct ClosedLoopModalGradient {
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd V, U, M;
  std::vector<Eigen::VectorXcd> beta, jump;
  std::vector<double> time;
  Eigen::MatrixXd Ox, Or;
};

// ... and to the closed loop itself: <Ac bar, dAc> + <N bar, dN> + <S bar, dS> +
// sum_i time bar_i dT_i + <Ox bar, dOx> + <Or bar, dOr> is dJ along any change.
struct ClosedLoopGradient {
  Eigen::MatrixXd Ac, N, S;
  std::vector<double> time;
  Eigen::MatrixXd Ox, Or;
};
ClosedLoopGradient ClosedLoopGradientOf(const PreviewClosedLoop& loop,
                                        const ModalDecomposition& modes,
                                        const std::vector<RoadStepHit>& hits,
                                        const ClosedLoopModalGradient& g);
// dJ along one direction (dOx, dOr: the changes of the gradient's output maps).
double Contract(const ClosedLoopGradient& g, const ClosedLoopTangent& d,
                const Eigen::Ref<const Eigen::MatrixXd>& dOx,
                const Eigen::Ref<const Eigen::MatrixXd>& dOr);

// The step-response Gramian of outputs o = Ox x + Or r (SpectralStepResponseGramian's value,
// by the projected route) and, for seeds Gbar_k, the closed-loop gradients of
// J_k = sum_ab (Gbar_k)_ab G_ab: the adjoint of StepResponseTangent's forward mode, one pass
// for all the seeds. `modes` decomposes loop.Ac; a previewed hit at t = 0 is treated as in
// StepResponseTangent (value of the unpreviewed hit, one-sided derivative).
class SpectralGramianAdjoint {
 public:
  SpectralGramianAdjoint(const PreviewClosedLoop& loop, const ModalDecomposition& modes,
                         const std::vector<RoadStepHit>& hits,
                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                         const Eigen::Ref<const Eigen::MatrixXd>& Or);
  const Eigen::MatrixXd& value() const { return value_; }
  std::vector<ClosedLoopGradient> Gradients(const std::vector<Eigen::MatrixXd>& seeds) const;

 private:
  PreviewClosedLoop loop_;
  ModalDecomposition modes_;
  std::vector<RoadStepHit> hits_;
  Eigen::MatrixXd Ox_, Or_, value_;
  internal::ProjectedGramianRecord record_;
};

// The output Gramian of the three state Gramians and its change along (dOx, dOr).
Eigen::MatrixXd OutputGramian(const StepResponseGramians& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                              const Eigen::Ref<const Eigen::MatrixXd>& Or);
Eigen::MatrixXd OutputGramianTangent(const StepResponseGramians& g,
                                     const StepResponseGramians& dg,
                                     const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                     const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                     const Eigen::Ref<const Eigen::MatrixXd>& dOx,
                                     const Eigen::Ref<const Eigen::MatrixXd>& dOr);

namespace internal {
// phi1(y) = (e^y - 1) / y and phi1'(y), accurate near y = 0.
std::complex<double> Phi1Derivative(std::complex<double> y);
// W(a, b, tau) = integral_0^tau e^{a s} e^{b (tau - s)} ds and its partial derivatives.
struct DividedDifferencePartials {
  std::complex<double> value, da, db, dtau;
};
DividedDifferencePartials ExpDividedDifferencePartials(std::complex<double> a,
                                                       std::complex<double> b, double tau);
// The same with ea = e^{a tau} and eb = e^{b tau} given (only the one of the exponent with the
// larger real part is used).
DividedDifferencePartials ExpDividedDifferencePartials(std::complex<double> a,
                                                       std::complex<double> b, double tau,
                                                       std::complex<double> ea,
                                                       std::complex<double> eb);
}  // namespace internal

}  // namespace halfcar
