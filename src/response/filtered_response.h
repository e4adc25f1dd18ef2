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

// integral_0^inf f f' dt of the filtered outputs (p x p), by the spectral route.
Eigen::MatrixXd FilteredStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                            const std::vector<LinearFilter>& filters);

}  // namespace halfcar
