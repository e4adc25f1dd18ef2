#pragma once
// The whole Monte Carlo check of one design, as `halfcar simulate` and the Monte Carlo
// figures of a study run it: the equivalent-linear fixed point (its gains drive the
// simulation), the band-limited linear reference for the road's cut-off, and the simulated
// realizations pooled into rms with sampling errors.
#include "simulation/band_limited_response.h"
#include "simulation/monte_carlo.h"
#include "solver/design_evaluation.h"

namespace halfcar {

struct DesignSimulation {
  DesignEvaluation linear;          // the equivalent-linear design whose gains are simulated
  HalfCarResponse band_limited;     // linear response to the road band-limited like the MC road
  Eigen::Matrix3d band_limited_weighted = Eigen::Matrix3d::Zero();  // its ISO 2631-1 weighted
                                                                    // body covariance
  MonteCarloResult monte_carlo;     // pooled statistics of the realizations
};

// Throws SolverError when the fixed point fails or a realization diverges, and
// std::invalid_argument when an options struct is not IsValid.
DesignSimulation SimulateDesign(const Design& design, const LinearizationOptions& linearization,
                                const MonteCarloOptions& options,
                                const MonteCarloProgressCallback& progress = nullptr,
                                FirstRealization* first = nullptr);

}  // namespace halfcar
