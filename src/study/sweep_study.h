#pragma once
// A sweep study: every point of the grid (or the listed points) evaluated in parallel, the
// best feasible point when the study has an objective, and the Monte Carlo points if asked.
#include <functional>
#include <optional>
#include <vector>

#include "spec/study_spec.h"
#include "study/design_evaluator.h"
#include "study/evaluation_store.h"
#include "study/monte_carlo_points.h"
#include "study/study_problem.h"

namespace halfcar {

struct SweepStudyResult {
  long points = 0;                       // the sweep's points, each one row
  std::optional<EvaluationRecord> best;  // the best feasible row (none: none, or no objective)
  std::optional<MonteCarloPoints> monte_carlo;
};

// Points per batch at least (more with many ranks and threads): with the rows of one batch,
// what a sweep holds in memory.
inline constexpr long kSweepChunk = 512;

// The rows of a batch, in sweep order, handed on as each batch ends (to evaluations.csv and
// the figures): the sweep keeps none of them, so its memory does not grow with its length.
using SweepRowsSink = std::function<void(const std::vector<EvaluationRecord>& rows)>;

// Points are evaluated on `threads` threads, in batches of kSweepChunk or more, with the same
// records as one batch of all; `want_road_psd` as in RunMonteCarloPoints. The rows are taken
// from `evaluator` (DesignEvaluator::TakeRecords) into `rows`.
SweepStudyResult RunSweepStudy(const StudySpec& spec, const StudyProblem& problem,
                               DesignEvaluator& evaluator, EvaluationStore& store, int threads,
                               bool want_road_psd, bool progress, const SweepRowsSink& rows);

}  // namespace halfcar
