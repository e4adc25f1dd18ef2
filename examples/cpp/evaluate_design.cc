// Evaluates one design: the statistical-linearization fixed point and the rms responses of
// the preview-controlled car, as `halfcar evaluate` does. Links halfcar::solver.
#include <cstdio>

#include "base/errors.h"
#include "seed_design.h"
#include "solver/statistical_linearization.h"

int main() {
  using namespace halfcar;
  const Design design = SeedDesign();
  try {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(design);
    const HalfCarResponse& r = s.response;
    std::printf("fixed point after %d iterations (residual %.2g)\n", s.iterations, s.residual);
    std::printf("front tyre deflection rms %.5g m, stroke %.5g m, control force %.5g N\n",
                r.front.tyre_deflection, r.front.suspension_stroke, r.front.control_force);
    std::printf("rear  tyre deflection rms %.5g m, stroke %.5g m, control force %.5g N\n",
                r.rear.tyre_deflection, r.rear.suspension_stroke, r.rear.control_force);
    std::printf("body heave acceleration rms %.5g m/s^2, performance index %.5g\n",
                r.heave_acceleration, r.performance_index);
    std::printf("front C_eq %.6g, K_eq %.6g 1/s\n", s.front.C, s.front.K);
  } catch (const SolverError& e) {  // no fixed point, no stabilizing controller, ...
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const InstallationError& e) {  // a plugin the solve fell back to is missing
    std::fprintf(stderr, "%s\n", e.what());
    return 4;
  }
  return 0;
}
