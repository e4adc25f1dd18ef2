// Evaluates one design as `halfcar evaluate` does: the statistical-linearization fixed point,
// the preview controller, the ISO 2631-1 weighted responses and every output of the output
// table (solver/output_table.h), in its layout's order. Links halfcar::solver.
#include <cstdio>
#include <string>

#include "base/errors.h"
#include "seed_design.h"
#include "solver/design_evaluation.h"

int main() {
  using namespace halfcar;
  Design design = SeedDesign();
  design.vehicle.points = {{"driver", 0.3}};  // a seat 0.3 m ahead of the centre of gravity
  try {
    const DesignEvaluation e = EvaluateDesign(design, {});
    // An output by its JSON Pointer, as the evaluate document and docs/spec.md name it.
    const auto value = [&](const char* pointer) { return e.value(*e.layout->Find(pointer)); };
    std::printf("fixed point after %d iterations (residual %.2g)\n", e.solution.iterations,
                e.solution.residual);
    std::printf("front tyre deflection rms %.5g m, stroke %.5g m, control force %.5g N\n",
                value("/rms/front/tyre_deflection"), value("/rms/front/suspension_stroke"),
                value("/rms/front/control_force"));
    std::printf("body heave acceleration rms %.5g m/s^2, performance index %.5g\n",
                value("/rms/body/heave_acceleration"), value("/performance_index"));
    // Every comfort and health number of the layout, with the unit the table gives it.
    for (const OutputLayout::Entry& entry : e.layout->entries()) {
      const OutputDeclaration& d = entry.declaration();
      const bool ride =
          entry.pointer.rfind("/comfort/", 0) == 0 || entry.pointer.rfind("/health/", 0) == 0;
      if (ride && d.kind == OutputKind::kNumber) {
        std::printf("%s = %.5g %s\n", entry.pointer.c_str(),
                    e.values[static_cast<std::size_t>(entry.offset)], std::string(d.unit).c_str());
      }
    }
  } catch (const SolverError& e) {  // no fixed point, no stabilizing controller, ...
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const InstallationError& e) {  // a plugin the solve fell back to is missing
    std::fprintf(stderr, "%s\n", e.what());
    return 4;
  }
  return 0;
}
