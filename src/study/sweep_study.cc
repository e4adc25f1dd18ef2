#include "study/sweep_study.h"

#include <algorithm>

#include "optimization/optimizer.h"
#include "study/progress.h"
#include "study/sweep.h"

namespace halfcar {

SweepStudyResult RunSweepStudy(const StudySpec& spec, const StudyProblem& problem,
                               DesignEvaluator& evaluator, EvaluationStore& store, int threads,
                               bool want_road_psd, bool progress, const SweepRowsSink& rows) {
  SweepStudyResult r;
  r.points = SweepPointCount(spec);
  Progress report("sweep", r.points, progress);
  // In chunks: a batch holds every design document, task and full output of its points until
  // it is recorded (about 30 kB a design), and its rows until they are handed on; the outputs
  // are in the store. Chunks are many times the workers, so that the few idle at a chunk's
  // end cost little.
  TaskExecutor* executor = evaluator.executor();
  const long workers = executor ? long(executor->ranks()) * executor->threads_per_rank()
                                : std::max(threads, 1);
  const long chunk = std::max(kSweepChunk, 32 * workers);
  const Problem& p = problem.problem;
  double best_value = 0;
  for (long first = 0; first < r.points; first += chunk) {
    const long end = std::min(r.points, first + chunk);
    evaluator.EvaluateBatch(SweepPoints(spec, first, end), threads, first,
                            [&](long done) { report.Update(first + done, evaluator.failed()); });
    const std::vector<EvaluationRecord> part = evaluator.TakeRecords();
    // The first of the best in sweep order, as over all rows at once.
    for (const EvaluationRecord& record : part) {
      if (p.objectives.empty()) break;
      const ProblemEvaluation& e = record.evaluation;
      if (!IsFeasible(p, e, spec.optimizer.constraint_tolerance)) continue;
      double v = e.metrics[p.objectives[0].metric];
      if (p.objectives[0].maximize) v = -v;
      if (!r.best || v < best_value) r.best = record, best_value = v;
    }
    if (rows) rows(part);
  }
  report.Finish(r.points, evaluator.failed());
  if (spec.monte_carlo) r.monte_carlo = RunMonteCarloPoints(spec, store, want_road_psd, progress,
                                                      evaluator.executor());
  return r;
}

}  // namespace halfcar
