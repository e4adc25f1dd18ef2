#pragma once
// Integral-square step response of filtered outputs, exactly: each filter's states are
// appended to the closed loop, and the spectral route (step_response.h) runs on the
// augmented system. For outputs o = Ox x + Or r and filters w_j' = A_j w_j + B_j o_j,
// f_j = C_j w_j + D_j o_j:
//   [x; w]' = [[Ac, 0], [B Ox, A_w]] [x; w] - [[N, 0], [-B Or, 0]] [r; 0].
// The preview signal keeps its form: e^{Ac_aug' t} [S d; 0] = [e^{Ac' t} S d; 0] because the
// augmented matrix is block lower triangular, so r_aug = [r; 0] with S_aug = diag(S, 0).
// The filters' poles are added to the closed loop's; they are stable and, for the ISO
// weightings, far from coinciding with the vehicle's modes (the decomposition says so if
// they do).
#include <vector>

#include <Eigen/Core>

#include "numerics/linear_filter.h"
#include "numerics/modal_sensitivity.h"
#include "response/step_response.h"
#include "response/step_response_tangent.h"

namespace halfcar {

struct AugmentedStepResponse {
  PreviewClosedLoop loop;
  std::vector<RoadStepHit> hits;
  Eigen::MatrixXd Ox, Or;  // rows: the filtered outputs
};

// `filters[j]` filters output row j of (Ox, Or).
AugmentedStepResponse AugmentWithFilters(const PreviewClosedLoop& loop,
                                         const std::vector<RoadStepHit>& hits,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                         const std::vector<LinearFilter>& filters);

// The modes of the augmented matrix [[Ac, 0], [E, A_w]] (E = B Ox, m x n) from those of Ac
// and of A_w, without a new eigen-decomposition: being block lower triangular, it keeps
// both sets of eigenvalues, with right eigenvectors [v_k; (lambda_k - A_w)^-1 E v_k] and
// [0; v_p], and left eigenvectors [u_k, 0] and [u_p E (mu_p - Ac)^-1, u_p]. Throws
// SolverError when a filter mode (nearly) coincides with a closed-loop mode, where the
// augmented matrix is (nearly) defective.
ModalDecomposition AugmentedModes(const ModalDecomposition& loop_modes,
                                  const ModalDecomposition& filter_modes,
                                  const Eigen::Ref<const Eigen::MatrixXd>& E);

// The decomposition of the filters' block-diagonal A_w, filter by filter.
ModalDecomposition FilterModes(const std::vector<LinearFilter>& filters);

// The first-order change of AugmentedModes along a change of the closed loop (its modes'
// change `loop_tangent`, DifferentiateModes of dAc) and of the coupling E (dE); the filter
// modes are constant. With Delta_pk = lambda_k - mu_p and G = (U_w E V) ./ Delta (the block
// below the closed loop's eigenvectors, [v_k; V_w G e_k]):
//   d lambda = [d lambda_loop; 0],   dG = (U_w dE V + U_w E dV - G diag(d lambda_loop)) ./ Delta,
//   dV_aug = [[dV, 0], [V_w dG, 0]],  dU_aug = [[dU, 0], [-(dG U + G dU), 0]].
// This is the change of the assembled decomposition itself (its normalization follows the
// closed loop's), which DifferentiateModes of the augmented matrix gives up to each
// eigenvector's own direction; the projectors v_k u_k agree.
ModalTangent DifferentiateAugmentedModes(const ModalDecomposition& loop_modes,
                                         const ModalTangent& loop_tangent,
                                         const ModalDecomposition& filter_modes,
                                         const Eigen::Ref<const Eigen::MatrixXd>& E,
                                         const Eigen::Ref<const Eigen::MatrixXd>& dE);

// integral_0^inf f f' dt of the filtered outputs (p x p), by the spectral route. With
// `loop_modes` (the decomposition of loop.Ac), the augmented decomposition is assembled by
// AugmentedModes (with `filter_modes`, FilterModes(filters), if given) and the Gramian
// projected interval by interval (ProjectedSpectralGramian): p n^2 work per interval for
// the n = 10 + 22 states of the ISO weightings, instead of a fresh decomposition and n^3.
Eigen::MatrixXd FilteredStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                            const std::vector<LinearFilter>& filters,
                                            const ModalDecomposition* loop_modes = nullptr,
                                            const ModalDecomposition* filter_modes = nullptr);

// FilteredStepResponseGramian (its value, the same bits) and its adjoint: for seeds Gbar_k
// (p x p, symmetric) the closed-loop gradients (ClosedLoopGradient, whose Ox, Or are those of
// the p filtered outputs' inputs) of J_k = sum_ab (Gbar_k)_ab G_ab, one pass for all seeds.
// The augmented route's modal gradient (ProjectedGramianAdjoint over the closed loop's modes,
// the filters' being constant) is carried back through the assembly of AugmentedModes, the
// augmented output maps and N: the closed loop's modes, M = U N U', the hits and Ox, Or.
// `loop_modes` decomposes loop.Ac; a previewed hit at t = 0 is treated as in
// StepResponseTangent.
class FilteredGramianAdjoint {
 public:
  FilteredGramianAdjoint(const PreviewClosedLoop& loop, const std::vector<RoadStepHit>& hits,
                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                         const Eigen::Ref<const Eigen::MatrixXd>& Or,
                         const std::vector<LinearFilter>& filters,
                         const ModalDecomposition& loop_modes,
                         const ModalDecomposition& filter_modes);
  const Eigen::MatrixXd& value() const { return value_; }
  std::vector<ClosedLoopGradient> Gradients(const std::vector<Eigen::MatrixXd>& seeds) const;

 private:
  PreviewClosedLoop loop_;
  std::vector<RoadStepHit> hits_;
  Eigen::MatrixXd Ox_, Or_;
  std::vector<LinearFilter> filters_;
  ModalDecomposition loop_modes_;
  AugmentedStepResponse augmented_;
  ModalDecomposition modes_;        // the augmented decomposition
  Eigen::MatrixXcd coupling_;       // G
  Eigen::MatrixXcd UwBw_;           // U_w B_w (m x p): filter mode p is driven by its output row
  Eigen::MatrixXd value_;
  internal::ProjectedGramianRecord record_;
};

}  // namespace halfcar
