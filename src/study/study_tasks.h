#pragma once
// The work a study hands to a TaskExecutor, computed by the same function on every rank:
// the evaluation of a design and the Monte Carlo simulation of one figure point. Both are
// pure functions of the design document, so they may run anywhere.
#include <string>

#include "base/task_executor.h"
#include "simulation/monte_carlo_options.h"

namespace halfcar {

namespace study_task {
// input: the design document (JSON text); output: its `evaluate` document without the spec
// echo. A design that cannot be evaluated is a failed outcome with the reason a study
// records ("invalid design: ...", the solver's message, "evaluation error: ...").
constexpr int kEvaluate = 1;
// input: the design document; output: the Monte Carlo point document (rms, rms_stderr,
// equivalent_linear, band_limited_linear, realizations, wall_time). Failure kInput for an
// invalid design, kSolver for a diverged realization or fixed point.
constexpr int kSimulate = 2;
// input: {"design": the design document, "gradient": [JSON Pointers of continuous design
// fields]}; output: as kEvaluate, with the "gradient" block of those fields' exact
// derivatives.
constexpr int kEvaluateGradient = 3;
}  // namespace study_task

// `base_dir` resolves relative files in the designs; `monte_carlo` are the simulations'
// settings, its `threads` the most realization threads of one point (a Monte Carlo task uses
// no more than the executor gives it).
TaskFunction MakeStudyTaskFunction(std::string base_dir, MonteCarloOptions monte_carlo);

}  // namespace halfcar
