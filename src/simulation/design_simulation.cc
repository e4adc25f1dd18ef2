#include "simulation/design_simulation.h"

#include <cmath>

namespace halfcar {

DesignSimulation SimulateDesign(const Design& design, const LinearizationOptions& linearization,
                                const MonteCarloOptions& options,
                                const MonteCarloProgressCallback& progress,
                                FirstRealization* first) {
  DesignSimulation s;
  s.linear = SolveEquivalentLinearization(design, linearization);
  s.band_limited = BandLimitedHalfCarResponse(design.vehicle, s.linear.model, s.linear.gains,
                                              design.control, design.road,
                                              2.0 * M_PI * options.road.cutoff_frequency,
                                              &s.band_limited_weighted);
  s.monte_carlo = RunMonteCarlo(design, s.linear, options, progress, first);
  return s;
}

}  // namespace halfcar
