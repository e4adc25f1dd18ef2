#include "study/optimize_study.h"

#include "base/number_text.h"
#include "study/progress.h"

namespace halfcar {

OptimizeStudyResult RunOptimizeStudy(const StudySpec& spec, const StudyProblem& problem,
                                     DesignEvaluator& evaluator, bool progress) {
  const OptimizerOptions& options = spec.optimizer;
  OptimizeStudyResult r;
  if (!spec.for_each) {
    Progress report("optimize", options.max_evaluations, progress);
    r.runs.push_back(Optimize(problem.problem, options, {}, report.OptimizerCallback()));
    report.Finish(r.runs.back().evaluations, r.runs.back().failed_evaluations);
    return r;
  }
  const ForEach& each = *spec.for_each;
  r.for_each_values = each.values;
  Eigen::VectorXd start;
  for (double value : each.values) {
    evaluator.SetFixed({value});
    Progress report("optimize " + each.path + " = " + FormatNumber(value),
                    options.max_evaluations, progress);
    OptimizationResult run = Optimize(problem.problem, options, start, report.OptimizerCallback());
    report.Finish(run.evaluations, run.failed_evaluations);
    const bool have = run.x.size() == static_cast<Eigen::Index>(problem.problem.variables.size());
    if (have && IsFeasible(problem.problem, run.best, options.constraint_tolerance)) {
      start = ToUnit(problem.problem, run.x);
    }
    r.runs.push_back(std::move(run));
  }
  return r;
}

}  // namespace halfcar
