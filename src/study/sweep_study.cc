#include "study/sweep_study.h"

#include <algorithm>

#include "optimization/optimizer.h"
#include "study/progress.h"
#include "study/sweep.h"

namespace halfcar {

SweepStudyResult RunSweepStudy(const StudySpec& spec, const StudyProblem& problem,
                               DesignEvaluator& evaluator, EvaluationStore& store, int threads,
                               bool want_road_psd, bool progress) {
  SweepStudyResult r;
  r.points = SweepPoints(spec);
  Progress report("sweep", static_cast<long>(r.points.size()), progress);
  // In chunks: a batch holds every design document, task and full output of its points until
  // it is recorded (about 30 kB a design), so one batch of all points made memory grow with
  // the sweep; between chunks only the rows' metrics stay (the outputs are in the store).
  // Chunks are many times the workers, so that the few idle at a chunk's end cost little.
  TaskExecutor* executor = evaluator.executor();
  const long workers = executor ? long(executor->ranks()) * executor->threads_per_rank()
                                : std::max(threads, 1);
  const long chunk = std::max(kSweepChunk, 32 * workers);
  const long total = static_cast<long>(r.points.size());
  for (long first = 0; first < total; first += chunk) {
    const long end = std::min(total, first + chunk);
    const std::vector<std::vector<double>> part(r.points.begin() + first, r.points.begin() + end);
    evaluator.EvaluateBatch(part, threads, first,
                            [&](long done) { report.Update(first + done, evaluator.failed()); });
  }
  report.Finish(static_cast<long>(r.points.size()), evaluator.failed());
  r.records = evaluator.records();

  const Problem& p = problem.problem;
  double best_value = 0;
  for (size_t i = 0; i < r.records.size() && !p.objectives.empty(); ++i) {
    const ProblemEvaluation& e = r.records[i].evaluation;
    if (!IsFeasible(p, e, spec.optimizer.constraint_tolerance)) continue;
    double v = e.metrics[p.objectives[0].metric];
    if (p.objectives[0].maximize) v = -v;
    if (r.best < 0 || v < best_value) r.best = static_cast<long>(i), best_value = v;
  }
  if (spec.monte_carlo) r.monte_carlo = RunMonteCarloPoints(spec, store, want_road_psd, progress,
                                                      evaluator.executor());
  return r;
}

}  // namespace halfcar
