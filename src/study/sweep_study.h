#pragma once
// A sweep study: every point of the grid (or the listed points) evaluated in parallel, the
// best feasible point when the study has an objective, and the Monte Carlo points if asked.
#include <optional>
#include <vector>

#include "spec/study_spec.h"
#include "study/design_evaluator.h"
#include "study/evaluation_store.h"
#include "study/monte_carlo_points.h"
#include "study/study_problem.h"

namespace halfcar {

struct SweepStudyResult {
  std::vector<std::vector<double>> points;  // variable values, in sweep order
  std::vector<EvaluationRecord> records;    // one per point, in sweep order
  long best = -1;  // index into records of the best feasible point (-1: none, or no objective)
  std::optional<MonteCarloPoints> monte_carlo;
};

// Points per batch at least (more with many ranks and threads): what a sweep holds in memory
// besides its rows' metrics.
inline constexpr long kSweepChunk = 512;

// Points are evaluated on `threads` threads, in batches of kSweepChunk or more, with the same
// records as one batch of all; `want_road_psd` as in RunMonteCarloPoints.
SweepStudyResult RunSweepStudy(const StudySpec& spec, const StudyProblem& problem,
                               DesignEvaluator& evaluator, EvaluationStore& store, int threads,
                               bool want_road_psd, bool progress);

}  // namespace halfcar
