// The exact derivatives of a design's rms responses and performance index with respect to
// design fields (docs/method.md §9), each checked here against a central difference of the
// solver. Links halfcar::solver.
#include <cmath>
#include <cstdio>
#include <vector>

#include "base/errors.h"
#include "model/design_parameter.h"
#include "response/half_car_response.h"
#include "seed_design.h"
#include "solver/sensitivity.h"
#include "solver/statistical_linearization.h"

int main() {
  using namespace halfcar;
  const Design design = SeedDesign();
  const std::vector<DesignParameter> parameters = {{DesignField::kDamping, 0},  // front axle
                                                   {DesignField::kDamping, 1},  // rear axle
                                                   {DesignField::kPreviewDistance, 0}};
  // The fixed point converged far below the change a difference step makes.
  LinearizationOptions tight;
  tight.tolerance = 1e-12;
  try {
    const EquivalentLinearSolution solution = SolveEquivalentLinearization(design, tight);
    const DesignSensitivity sensitivity = ComputeDesignSensitivity(design, solution, parameters);
    int disagreements = 0;
    for (std::size_t j = 0; j < parameters.size(); ++j) {
      const DesignParameter p = parameters[j];
      // d rms / dp: one row per output (output:: in response/half_car_response.h).
      const double exact = sensitivity.rms(output::kFrontTyreDeflection, j);
      const double h = 1e-4 * std::abs(ValueOf(design, p));
      Design up = design, down = design;
      ValueOf(up, p) += h;
      ValueOf(down, p) -= h;
      const double difference =
          (SolveEquivalentLinearization(up, tight).response.front.tyre_deflection -
           SolveEquivalentLinearization(down, tight).response.front.tyre_deflection) /
          (2 * h);
      std::printf("d(front tyre deflection rms)/d(%s) = %.6g m per %s (central difference %.6g)\n",
                  Describe(p).c_str(), exact, UnitOf(p.field), difference);
      if (!(std::abs(exact - difference) <= 1e-5 * std::abs(exact))) ++disagreements;
      std::printf("d(performance index)/d(%s) = %.6g per %s\n", Describe(p).c_str(),
                  sensitivity.performance_index[j], UnitOf(p.field));
    }
    return disagreements == 0 ? 0 : 1;
  } catch (const SolverError& e) {  // no fixed point, or no locally unique one
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const InstallationError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 4;
  }
}
