#include "study/pareto_study.h"

#include "study/progress.h"

namespace halfcar {

ParetoResult RunParetoStudy(const StudySpec& spec, const StudyProblem& problem, bool progress) {
  Progress report("pareto", 0, progress);
  const ParetoResult r = ComputeParetoFront(problem.problem, spec.pareto, report.OptimizerCallback());
  report.Finish(r.evaluations_used, r.failed_evaluations);
  return r;
}

}  // namespace halfcar
