#include "study/correction.h"

#include <limits>

#include "base/number_text.h"
#include "study/progress.h"

namespace halfcar {

namespace {

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

}  // namespace

namespace {

// One run's correction: `model` (the study's problem, or a Pareto point's) from its optimum
// `start`, the truth the nonlinear estimates of the verification's simulations.
CorrectedRun CorrectRun(const StudySpec& spec, const StudyProblem& problem, const Problem& model,
                        const OptimizerOptions& options, const OptimizationResult& start,
                        std::string label, std::vector<double> fixed, bool best,
                        DesignEvaluator& evaluator, EvaluationStore& store, bool progress,
                        TaskExecutor* executor, int threads) {
  const StudyVerify& verify = *spec.verify;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index metrics = static_cast<Eigen::Index>(problem.metrics.size());
  CorrectedRun corrected;
  corrected.label = std::move(label);
  corrected.fixed = std::move(fixed);
  corrected.best = best;
  corrected.model = model;
  const TruthFunction truth = [&](const Eigen::VectorXd& x) {
    ProblemEvaluation unknown;  // the verification reads the simulation's own EL values
    const VerificationResult v = VerifyDesigns(spec, verify, evaluator, problem,
                                               {{corrected.label, corrected.fixed, ToStd(x), unknown, {}}},
                                               store, false, executor, threads);
    TruthValue t;
    const DesignVerification& d = v.designs.front();
    t.ok = d.ok;
    t.reason = d.reason;
    t.metrics = Eigen::VectorXd::Constant(metrics, kNaN);
    t.standard_error = Eigen::VectorXd::Constant(metrics, kNaN);
    for (size_t k = 0; k < verify.metrics.size() && d.ok; ++k) {
      // A metric the Monte Carlo cannot judge is not corrected either (its bias is 0).
      if (!UnjudgedReason(verify, verify.metrics[k]).empty()) continue;
      const int m = problem.MetricIndex(verify.metrics[k]);
      t.metrics[m] = d.metrics[k].nonlinear_estimate;
      t.standard_error[m] = d.metrics[k].standard_error;
    }
    corrected.simulations.push_back(d);
    return t;
  };
  Progress report("correct " + corrected.label, verify.max_iterations, progress, "corrected optimizations");
  corrected.mapping = CorrectByOutputSpaceMapping(model, options, start, truth, verify.max_iterations,
                                                  [&](int k) { report.Update(k, 0); });
  report.Finish(static_cast<long>(corrected.mapping.iterates.size()) - 1, 0);
  return corrected;
}

}  // namespace

std::vector<CorrectedRun> CorrectOptimizeStudy(const StudySpec& spec, const StudyProblem& problem,
                                               DesignEvaluator& evaluator, EvaluationStore& store,
                                               const OptimizeStudyResult& optimum, bool progress,
                                               TaskExecutor* executor, int threads) {
  std::vector<CorrectedRun> out;
  for (size_t i = 0; i < optimum.runs.size(); ++i) {
    const OptimizationResult& run = optimum.runs[i];
    // A run without a design has nothing to correct (nor to verify); one whose best evaluation
    // failed is a run the mapping declines, in words.
    if (run.x.size() != static_cast<Eigen::Index>(problem.problem.variables.size())) continue;
    if (optimum.for_each_values.empty()) {
      out.push_back(CorrectRun(spec, problem, problem.problem, spec.optimizer, run, "optimum", {}, true,
                               evaluator, store, progress, executor, threads));
    } else {
      const double value = optimum.for_each_values[i];
      evaluator.SetFixed({value});
      out.push_back(CorrectRun(spec, problem, problem.problem, spec.optimizer, run,
                               spec.for_each->path + " = " + FormatNumber(value), {value}, false,
                               evaluator, store, progress, executor, threads));
    }
  }
  return out;
}

std::vector<CorrectedRun> CorrectParetoStudy(const StudySpec& spec, const StudyProblem& problem,
                                             DesignEvaluator& evaluator, EvaluationStore& store,
                                             const ParetoResult& front, bool progress,
                                             TaskExecutor* executor, int threads) {
  std::vector<CorrectedRun> out;
  // The points in pareto.csv's order, labelled as the verification labels them.
  const std::vector<ReportedDesign> points = ReportedDesigns(spec, problem, nullptr, nullptr, &front);
  const Problem& base = problem.problem;
  for (const ReportedDesign& point : points) {
    if (!point.evaluation.ok) continue;
    // The first objective at the point's own levels of the others: an epsilon-constraint
    // problem whose optimum is the point itself on the linearization.
    Problem model = base;
    model.objectives = {base.objectives[0]};
    for (size_t j = 1; j < base.objectives.size(); ++j) {
      Constraint level;
      level.metric = base.objectives[j].metric;
      const double value = point.evaluation.metrics[level.metric];
      (base.objectives[j].maximize ? level.min : level.max) = value;
      model.constraints.push_back(level);
    }
    OptimizationResult start;
    start.success = true;
    start.x = Eigen::Map<const Eigen::VectorXd>(point.values.data(), static_cast<Eigen::Index>(point.values.size()));
    start.best = point.evaluation;
    out.push_back(CorrectRun(spec, problem, model, spec.pareto.optimizer, start, point.label, {},
                             point.label == "knee", evaluator, store, progress, executor, threads));
  }
  return out;
}

std::vector<ReportedDesign> CorrectedDesigns(const StudySpec& spec, const StudyProblem& problem,
                                             const std::vector<CorrectedRun>& runs) {
  std::vector<ReportedDesign> out;
  const StudyVerify& verify = *spec.verify;
  for (const CorrectedRun& run : runs) {
    const MappingIterate& chosen = run.mapping.iterates[static_cast<size_t>(run.mapping.chosen)];
    ReportedDesign corrected{run.label, run.fixed, ToStd(chosen.x), chosen.model, {}};
    for (const std::string& m : verify.metrics) {
      corrected.bias.push_back(chosen.bias.size() ? chosen.bias[problem.MetricIndex(m)] : 0.0);
    }
    out.push_back(std::move(corrected));
    const MappingIterate& linear = run.mapping.iterates.front();
    out.push_back({run.label == "optimum" ? "linear optimum" : run.label + " linear", run.fixed,
                   ToStd(linear.x), linear.model, {}});
  }
  return out;
}

}  // namespace halfcar
