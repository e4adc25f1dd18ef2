#pragma once
// The Monte Carlo part of a sweep study (paper Figs. 9-13): the nonlinear half car simulated
// with the equivalent-linear gains at each (x, series) pair, its rms with sampling error next
// to the equivalent-linear and band-limited linear rms. Each simulation is kept in the
// evaluation store like a design evaluation, so a resumed run repeats none.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/task_executor.h"
#include "model/design.h"
#include "simulation/monte_carlo.h"
#include "spec/study_spec.h"
#include "study/evaluation_store.h"

namespace halfcar {

struct MonteCarloPoint {
  double x = 0, series = 0;  // values of the figure's x and series variables
  // rms, rms_stderr, equivalent_linear, band_limited_linear (rms trees), realizations,
  // wall_time: the same document whether computed now or taken from the store.
  nlohmann::json result;
};

struct MonteCarloPoints {
  std::vector<MonteCarloPoint> points;  // series value by series value, x fastest
  long computed = 0, from_store = 0;
  // Realization 0 of the first point, for the road PSD figure (only if asked for).
  std::optional<FirstRealization> first;
  Design first_design;
};

// Simulates (or takes from `store`) every point of spec.monte_carlo: the missing ones as one
// batch on `executor` (running MakeStudyTaskFunction; null: on this process's threads, the
// Monte Carlo block's `threads`), each stored as it completes. With `want_road_psd`
// realization 0 of the first point is simulated again for its histories. Throws SolverError if a simulation diverges
// (the first such point's error, in point order).
MonteCarloPoints RunMonteCarloPoints(const StudySpec& spec, EvaluationStore& store,
                                     bool want_road_psd, bool progress,
                                     TaskExecutor* executor = nullptr);

}  // namespace halfcar
