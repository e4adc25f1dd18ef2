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
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "numerics/modal_decomposition.h"
#include "response/step_response.h"

namespace halfcar {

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
