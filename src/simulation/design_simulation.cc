#include "simulation/design_simulation.h"

#include <cmath>

namespace halfcar {

DesignSimulation SimulateDesign(const Design& design, const LinearizationOptions& linearization,
                                const MonteCarloOptions& options,
                                const MonteCarloProgressCallback& progress,
                                FirstRealization* first) {
  DesignSimulation s;
  s.linear = EvaluateDesign(design, linearization);
  const EquivalentLinearSolution& linear = s.linear.solution;
  s.band_limited = BandLimitedHalfCarResponse(design.vehicle, linear.model, linear.gains,
                                              design.control, design.road,
                                              2.0 * M_PI * options.road.cutoff_frequency,
                                              &s.band_limited_weighted);
  s.monte_carlo = RunMonteCarlo(design, linear, options, progress, first);
  return s;
}

}  // namespace halfcar
