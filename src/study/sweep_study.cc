#include "study/sweep_study.h"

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
  evaluator.EvaluateBatch(r.points, threads, 0,
                          [&](long done) { report.Update(done, evaluator.failed()); });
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
