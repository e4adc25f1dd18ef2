#include "study/correction.h"

#include <limits>

#include "base/number_text.h"
#include "study/progress.h"

namespace halfcar {

namespace {

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

}  // namespace

std::vector<CorrectedRun> CorrectOptimizeStudy(const StudySpec& spec, const StudyProblem& problem,
                                               DesignEvaluator& evaluator, EvaluationStore& store,
                                               const OptimizeStudyResult& optimum, bool progress,
                                               TaskExecutor* executor, int threads) {
  const StudyVerify& verify = *spec.verify;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index metrics = static_cast<Eigen::Index>(problem.metrics.size());
  std::vector<CorrectedRun> out;
  for (size_t i = 0; i < optimum.runs.size(); ++i) {
    const OptimizationResult& run = optimum.runs[i];
    if (run.x.size() != static_cast<Eigen::Index>(spec.variables.size()) || !run.best.ok) continue;
    CorrectedRun corrected;
    if (optimum.for_each_values.empty()) {
      corrected.label = "optimum";
    } else {
      const double value = optimum.for_each_values[i];
      corrected.fixed = {value};
      corrected.label = spec.for_each->path + " = " + FormatNumber(value);
      evaluator.SetFixed({value});
    }
    const TruthFunction truth = [&](const Eigen::VectorXd& x) {
      ProblemEvaluation model;  // the verification reads the simulation's own EL values
      const VerificationResult v = VerifyDesigns(spec, verify, evaluator, problem,
                                                 {{corrected.label, corrected.fixed, ToStd(x), model, {}}},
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
    Progress report("correct " + corrected.label, verify.max_iterations, progress,
                    "corrected optimizations");
    corrected.mapping = CorrectByOutputSpaceMapping(problem.problem, spec.optimizer, run, truth,
                                                    verify.max_iterations,
                                                    [&](int k) { report.Update(k, 0); });
    report.Finish(static_cast<long>(corrected.mapping.iterates.size()) - 1, 0);
    out.push_back(std::move(corrected));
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
    out.push_back({run.fixed.empty() ? "linear optimum" : run.label + " linear", run.fixed,
                   ToStd(linear.x), linear.model, {}});
  }
  return out;
}

}  // namespace halfcar
