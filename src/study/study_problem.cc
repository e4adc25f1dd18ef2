#include "study/study_problem.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "base/errors.h"
#include "report/evaluation_report.h"
#include "spec/design_pointer.h"
#include "spec/json_pointer.h"
#include "spec/json_reader.h"
#include "study/sweep.h"

namespace halfcar {

namespace {

// The outputs of the first design resolve every metric the study names.
DesignOutcome CheckMetrics(const StudySpec& spec, DesignEvaluator& evaluator,
                           const std::vector<double>& first) {
  const DesignOutcome probe = evaluator.EvaluateDesign(first);
  if (!probe.ok) {
    throw SolverError("the study's first design cannot be evaluated, so its metrics cannot be "
                      "checked: " + probe.reason);
  }
  const std::string expected =
      "a JSON Pointer to a number in the evaluate output (e.g. /rms/body/heave_acceleration, "
      "/rms/front/tyre_deflection, /performance_index)";
  auto check = [&](const std::string& path, const std::string& metric) {
    if (!probe.Value(metric)) Fail(path, metric, expected);
  };
  for (size_t i = 0; i < spec.objectives.size(); ++i) {
    check("/study/objectives/" + std::to_string(i) + "/metric", spec.objectives[i].metric);
  }
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    check("/study/constraints/" + std::to_string(i) + "/metric", spec.constraints[i].metric);
  }
  for (size_t i = 0; i < spec.figures.size(); ++i) {
    check("/study/figures/" + std::to_string(i) + "/y", spec.figures[i].y);
  }
  for (size_t i = 0; spec.monte_carlo && i < spec.monte_carlo->figures.size(); ++i) {
    check("/study/monte_carlo/figures/" + std::to_string(i) + "/y",
          spec.monte_carlo->figures[i].y);
  }
  return probe;
}

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

bool Controlled(const StudySpec& spec) {
  const nlohmann::json* law = spec.design.contains("control") ? &spec.design["control"] : nullptr;
  return law && law->value("law", "") == "preview_lqr";
}

// The design fields the variables name, for exact gradients; InputError naming the variable
// (or the metric) that has no exact derivative.
std::vector<DesignParameter> GradientParameters(const StudySpec& spec) {
  const std::string hint = " (or \"gradient\": \"finite_difference\" in /study/optimizer)";
  std::vector<DesignParameter> parameters;
  for (size_t i = 0; i < spec.variables.size(); ++i) {
    const std::optional<DesignParameter> p = DesignParameterAt(spec.variables[i].path);
    if (!p) {
      Fail("/study/variables/" + std::to_string(i) + "/path", spec.variables[i].path,
           "a continuous design field for exact gradients" + hint);
    }
    parameters.push_back(*p);
  }
  auto check = [&](const std::string& path, const std::string& metric) {
    const std::optional<OutputMatch> output = MatchOutput(metric);
    if (!output || !output->declaration->differentiable ||
        (output->declaration->controlled_only && !Controlled(spec))) {
      Fail(path, metric,
           "a metric with an exact derivative: the unweighted rms of the axles and of the body "
           "at the centre of gravity, /performance_index or /linearization/<axle>/C_eq, K_eq" +
               hint);
    }
  };
  for (size_t i = 0; i < spec.objectives.size(); ++i) {
    check("/study/objectives/" + std::to_string(i) + "/metric", spec.objectives[i].metric);
  }
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    check("/study/constraints/" + std::to_string(i) + "/metric", spec.constraints[i].metric);
  }
  return parameters;
}

}  // namespace

bool UsesExactGradient(const StudySpec& spec) {
  const bool gradient_based =
      (spec.kind == StudyKind::kOptimize && spec.optimizer.UsesGradient()) ||
      (spec.kind == StudyKind::kPareto && spec.pareto.method != ParetoMethod::kNsga2 &&
       spec.pareto.optimizer.UsesGradient());
  return gradient_based && spec.optimizer.gradient == GradientMethod::kExact;
}

int StudyProblem::MetricIndex(const std::string& metric) const {
  return static_cast<int>(std::find(metrics.begin(), metrics.end(), metric) - metrics.begin());
}

double StudyProblem::Metric(const ProblemEvaluation& evaluation, const std::string& metric) const {
  return evaluation.ok ? evaluation.metrics[MetricIndex(metric)]
                       : std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> FirstDesignValues(const StudySpec& spec) {
  if (spec.kind == StudyKind::kSweep) return SweepPoints(spec, 0, 1).front();
  std::vector<double> v;
  for (const auto& variable : spec.variables) v.push_back(variable.initial);
  return v;
}

StudyProblem MakeStudyProblem(const StudySpec& spec, DesignEvaluator& evaluator, int threads) {
  StudyProblem s;
  const bool exact = UsesExactGradient(spec);
  if (exact) evaluator.SetGradient(GradientParameters(spec));
  const DesignOutcome first = CheckMetrics(spec, evaluator, FirstDesignValues(spec));
  // Every number of the evaluate document, in its order. /road echoes the design's own road
  // (the resolved roughness and the speed): an input the variables and for_each columns
  // already hold, not a response.
  nlohmann::json document = nlohmann::json::object();
  WriteOutputs(*first.layout, first.values, document);
  s.metrics = NumericLeaves(document, {"/road"});
  std::vector<std::string> required;
  for (const auto& o : spec.objectives) required.push_back(o.metric);
  for (const auto& k : spec.constraints) required.push_back(k.metric);
  for (const auto& m : required) {
    if (std::find(s.metrics.begin(), s.metrics.end(), m) == s.metrics.end()) s.metrics.push_back(m);
  }
  evaluator.SetMetrics(s.metrics, required);

  Problem& p = s.problem;
  p.variables = ToOptimizationVariables(spec);
  p.metric_names = s.metrics;
  for (const auto& o : spec.objectives) p.objectives.push_back({s.MetricIndex(o.metric), o.maximize});
  for (const auto& k : spec.constraints) {
    p.constraints.push_back({s.MetricIndex(k.metric), k.min, k.max, k.scale});
  }
  p.supplies_jacobian = exact;
  p.evaluate = [&evaluator](const Eigen::VectorXd& x) { return evaluator.Evaluate(ToStd(x)); };
  p.evaluate_batch = [&evaluator, threads](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<std::vector<double>> points;
    for (const Eigen::VectorXd& x : xs) points.push_back(ToStd(x));
    return evaluator.EvaluateBatch(points, threads);
  };
  // Independent runs (the sub-problems of a Pareto sweep) side by side only when an executor
  // spreads the evaluations over ranks: twice as many as there are threads, so that every
  // thread has work while some runs are between evaluations. On one process they run in
  // turn, each batch on `threads` threads. The records are the same either way.
  const TaskExecutor* executor = evaluator.executor();
  const int concurrency = executor ? 2 * executor->ranks() * executor->threads_per_rank() : 1;
  p.run_independent = [&evaluator, concurrency](int count, const std::function<void(int)>& job) {
    evaluator.RunIndependent(count, concurrency, job);
  };
  return s;
}

}  // namespace halfcar
