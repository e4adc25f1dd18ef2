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
#include "response/step_response.h"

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

}  // namespace halfcar
