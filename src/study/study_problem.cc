#include "study/study_problem.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "base/did_you_mean.h"
#include "base/errors.h"
#include "report/evaluation_report.h"
#include "solver/plausibility.h"
#include "spec/design_pointer.h"
#include "spec/json_pointer.h"
#include "spec/json_reader.h"
#include "spec/scenario_metric.h"
#include "study/sweep.h"

namespace halfcar {

namespace {

// The output layouts the study's designs can have: the first design's, and where a sweep
// varies the control law, the other law's too (a passive design has no performance index).
std::vector<std::shared_ptr<const OutputLayout>> StudyLayouts(const StudySpec& spec,
                                                              const std::shared_ptr<const OutputLayout>& first) {
  std::vector<std::shared_ptr<const OutputLayout>> layouts = {first};
  for (const StudyVariable& v : spec.variables) {
    if (!v.choice || v.choice->choice != DesignChoice::kControlLaw) continue;
    for (double value : v.values) {
      OutputShape shape = first->shape();
      shape.controlled = v.choice->choices[static_cast<size_t>(value)] != "passive";
      std::shared_ptr<const OutputLayout> layout = LayoutOf(shape);
      if (std::find(layouts.begin(), layouts.end(), layout) == layouts.end()) layouts.push_back(layout);
    }
  }
  return layouts;
}

// Every output of the layouts as a document (values 0): its structure, for the columns.
nlohmann::json OutputsDocument(const std::vector<std::shared_ptr<const OutputLayout>>& layouts) {
  nlohmann::json document = nlohmann::json::object();
  for (const auto& layout : layouts) {
    nlohmann::json one = nlohmann::json::object();
    WriteOutputs(*layout, std::vector<double>(static_cast<size_t>(layout->value_count()), 0.0), one);
    document.merge_patch(one);
  }
  return document;
}

// The first design evaluates, and every metric the study names is a number among the outputs
// its designs can have; else an InputError naming the metric, the closest output and the
// places (or axles) the design has for that output.
DesignOutcome CheckMetrics(const StudySpec& spec, DesignEvaluator& evaluator,
                           const std::vector<double>& first,
                           std::vector<std::shared_ptr<const OutputLayout>>* layouts) {
  const std::vector<DesignOutcome> probes = evaluator.EvaluateScenarios(first);
  for (size_t k = 0; k < probes.size(); ++k) {
    if (probes[k].ok) continue;
    const std::string in = spec.scenarios.empty() ? "" : " in scenario " + spec.scenarios[k].name;
    throw SolverError("the study's first design cannot be evaluated" + in +
                      ", so its metrics cannot be checked: " + probes[k].reason);
  }
  const DesignOutcome& probe = probes.front();
  layouts->clear();
  for (const DesignOutcome& p : probes) {
    for (const auto& layout : StudyLayouts(spec, p.layout)) {
      if (std::find(layouts->begin(), layouts->end(), layout) == layouts->end()) layouts->push_back(layout);
    }
  }
  const std::vector<std::string> numbers = NumericLeaves(OutputsDocument(*layouts));
  const std::string expected =
      "a JSON Pointer to a number in the evaluate output (e.g. /rms/body/heave_acceleration, "
      "/rms/front/tyre_deflection, /performance_index)";
  auto check = [&](const std::string& path, const std::string& metric) {
    if (std::find(numbers.begin(), numbers.end(), metric) != numbers.end()) return;
    std::string hint;
    if (const std::string guess = DidYouMean(metric, numbers); !guess.empty()) hint += "; " + guess;
    if (const std::optional<OutputMatch> match = MatchOutput(metric)) {
      const OutputDeclaration& d = *match->declaration;
      std::vector<std::string> instances;
      for (const auto& layout : *layouts) {
        for (const OutputLayout::Entry& e : layout->entries()) {
          if (e.id != d.id) continue;  // another row's instance may name no place of this one
          const std::string name = layout->InstanceName(d.scope, e.instance);
          if (std::find(instances.begin(), instances.end(), name) == instances.end()) {
            instances.push_back(name);
          }
        }
      }
      // After "did you mean ...?" a sentence, else a clause.
      const std::string then = hint.empty() ? "; " : " ";
      if (d.kind == OutputKind::kLabel) {
        hint += then + std::string(d.pointer) + " is a label (a column of evaluations.csv), not a number";
      } else if (instances.empty()) {
        hint += then + "this design has no " + std::string(d.pointer) +
                (d.controlled_only ? " (a passive design has none)" : "");
      } else if (d.scope != OutputScope::kOne) {
        std::string list;
        for (const std::string& i : instances) list += (list.empty() ? "" : ", ") + i;
        hint += then + std::string(d.pointer) + " exists for " + list;
      }
    }
    Fail(path, metric, expected + hint + "; halfcar outputs lists every output");
  };
  // With scenarios a metric is /scenarios/<scenario or aggregate><output>: the name must be
  // one, the output one of the outputs'.
  const auto check_named = [&](const std::string& path, const std::string& metric) {
    if (spec.scenarios.empty()) return check(path, metric);
    const std::string_view name = ScenarioOf(metric);
    bool known = name == "max" || name == "mean" || name == "weighted";
    std::string names;
    for (const StudyScenario& scenario : spec.scenarios) {
      known = known || scenario.name == name;
      names += (names.empty() ? "" : ", ") + scenario.name;
    }
    if (!known) {
      Fail(path, metric, "/scenarios/<name><output pointer> of a scenario of the study (" + names +
                             "), or an output pointer with \"over\"");
    }
    check(path, std::string(ScenarioOutput(metric)));
  };
  for (size_t i = 0; i < spec.objectives.size(); ++i) {
    check_named("/study/objectives/" + std::to_string(i) + "/metric", spec.objectives[i].metric);
  }
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    const size_t index = spec.scenarios.empty() ? i : spec.constraints[i].index;
    check_named("/study/constraints/" + std::to_string(index) + "/metric", spec.constraints[i].metric);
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

// The plausibility warnings of the first design (its inputs and outputs), and of the first
// implausible value (a speed, a roughness) each variable and for_each takes.
std::vector<std::string> StudyPlausibility(const StudySpec& spec, const DesignEvaluator& evaluator,
                                           const DesignOutcome& first) {
  std::vector<std::string> out;
  DesignEvaluation evaluation;
  evaluation.layout = first.layout;
  evaluation.values = first.values;
  std::vector<double> fixed;
  if (spec.for_each) fixed.push_back(spec.for_each->values.front());
  // With scenarios: the first scenario's design (`first` is its outcome).
  const StudyDesigns& designs = evaluator.designs();
  const int scenario = designs.scenario_count() > 0 ? 0 : -1;
  const std::vector<double> values = designs.ScenarioValues(FirstDesignValues(spec), scenario);
  const Design design = (scenario >= 0 ? designs.InScenario(0) : designs).Read(fixed, values).design;
  const std::string where =
      scenario >= 0 ? "first design (scenario " + designs.scenario(0).name + "): " : "first design: ";
  for (const std::string& w : PlausibilityWarnings(design, evaluation)) out.push_back(where + w);
  const auto check = [&](const std::string& path, const std::vector<double>& values, const std::string& at) {
    const std::optional<DesignParameter> p = DesignParameterAt(path);
    if (!p) return;
    for (size_t i = 0; i < values.size(); ++i) {
      const std::string w = PlausibilityOfValue(p->field, values[i]);
      if (w.empty()) continue;
      out.push_back(at + (at.back() == 's' ? "/" + std::to_string(i) : "") + ": " + w);
      return;
    }
  };
  for (size_t i = 0; i < spec.variables.size(); ++i) {
    const StudyVariable& v = spec.variables[i];
    const std::string at = "/study/variables/" + std::to_string(i);
    if (spec.kind == StudyKind::kSweep) {
      check(v.path, v.values, at + "/values");
    } else {
      check(v.path, {v.upper}, at + "/upper");
    }
  }
  if (spec.for_each) check(spec.for_each->path, spec.for_each->values, "/study/for_each/values");
  return out;
}

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

bool Controlled(const StudySpec& spec) {
  const nlohmann::json* law = spec.design.contains("control") ? &spec.design["control"] : nullptr;
  return law && law->value("law", "") == "preview_lqr";
}

// The metric an objective or constraint names in the study document (before scenarios expand
// or aggregate it), for messages.
std::string GivenMetric(const StudySpec& spec, const std::string& path, const std::string& metric) {
  try {
    const nlohmann::json& given = spec.document.at(nlohmann::json::json_pointer(path));
    if (given.is_string()) return given.get<std::string>();
  } catch (const nlohmann::json::exception&) {
  }
  return metric;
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
    const std::optional<OutputMatch> output = MatchOutput(std::string(ScenarioOutput(metric)));
    if (!output || !output->declaration->differentiable ||
        (output->declaration->controlled_only && !Controlled(spec))) {
      Fail(path, GivenMetric(spec, path, metric),
           "a metric with an exact derivative: every number of the response (rms, comfort, "
           "road holding, working space, health), /performance_index, /road/roughness, "
           "/road/speed or /linearization/<axle>/C_eq, K_eq; not a label or a count" +
               hint);
    }
  };
  for (size_t i = 0; i < spec.objectives.size(); ++i) {
    check("/study/objectives/" + std::to_string(i) + "/metric", spec.objectives[i].metric);
  }
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    const size_t index = spec.scenarios.empty() ? i : spec.constraints[i].index;
    check("/study/constraints/" + std::to_string(index) + "/metric", spec.constraints[i].metric);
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
  for (const Variable& variable : ToOptimizationVariables(spec)) v.push_back(variable.initial);
  return v;
}

StudyProblem MakeStudyProblem(const StudySpec& spec, DesignEvaluator& evaluator, int threads) {
  StudyProblem s;
  const bool exact = UsesExactGradient(spec);
  evaluator.SetThreads(threads);
  // Only the objectives' and constraints' derivatives: the reduced route's adjoint pays per
  // output read, not per parameter. With scenarios every scenario's value of each is required
  // too (an aggregate is made of them).
  std::vector<std::string> required, outputs;
  for (const auto& o : spec.objectives) required.push_back(o.metric);
  for (const auto& k : spec.constraints) required.push_back(k.metric);
  for (const std::string& m : std::vector<std::string>(required)) {
    const std::string output(ScenarioOutput(m));
    if (std::find(outputs.begin(), outputs.end(), output) == outputs.end()) outputs.push_back(output);
  }
  for (const StudyScenario& scenario : spec.scenarios) {
    for (const std::string& output : outputs) {
      const std::string m = ScenarioMetric(scenario.name, output);
      if (std::find(required.begin(), required.end(), m) == required.end()) required.push_back(m);
    }
  }
  if (exact) evaluator.SetGradient(GradientParameters(spec), outputs);
  std::vector<std::shared_ptr<const OutputLayout>> layouts;
  const DesignOutcome first = CheckMetrics(spec, evaluator, FirstDesignValues(spec), &layouts);
  s.warnings = StudyPlausibility(spec, evaluator, first);
  // Every number of the evaluate document, in its order, then every label, in the layouts'
  // order (the resolved road class, the comfort reaction, ...; their indices are the values).
  // Not the speed, always an input of the design, nor an output a variable's column holds.
  std::vector<std::string> skip = {"/road/speed"};
  for (const auto& paths : {evaluator.fixed_paths(), evaluator.variable_paths()}) {
    skip.insert(skip.end(), paths.begin(), paths.end());
  }
  std::vector<std::string> outputs_listed = NumericLeaves(OutputsDocument(layouts), skip);
  for (const auto& layout : layouts) {
    for (const OutputLayout::Entry& e : layout->entries()) {
      const bool listed = std::find(outputs_listed.begin(), outputs_listed.end(), e.pointer) != outputs_listed.end();
      const bool skipped = std::find(skip.begin(), skip.end(), e.pointer) != skip.end();
      if (e.declaration().kind == OutputKind::kLabel && !listed && !skipped) outputs_listed.push_back(e.pointer);
    }
  }
  // With scenarios every output once per scenario, scenario after scenario; the aggregates
  // the objectives and constraints name follow.
  if (spec.scenarios.empty()) {
    s.metrics = std::move(outputs_listed);
  } else {
    for (const StudyScenario& scenario : spec.scenarios) {
      for (const std::string& m : outputs_listed) s.metrics.push_back(ScenarioMetric(scenario.name, m));
    }
  }
  for (const auto& m : required) {
    if (std::find(s.metrics.begin(), s.metrics.end(), m) == s.metrics.end()) s.metrics.push_back(m);
  }
  evaluator.SetMetrics(s.metrics, required);
  for (const std::string& m : s.metrics) {
    const std::optional<OutputMatch> match = MatchOutput(std::string(ScenarioOutput(m)));
    s.declarations.push_back(match ? match->declaration : nullptr);
  }

  Problem& p = s.problem;
  p.variables = ToOptimizationVariables(spec);
  p.metric_names = s.metrics;
  for (const auto& o : spec.objectives) {
    Objective objective{s.MetricIndex(o.metric), o.maximize, {}};
    // The worst case: gradient-based optimizers see its epigraph form.
    if (o.over == ScenarioAggregate::kMax) {
      for (const StudyScenario& scenario : spec.scenarios) {
        objective.epigraph_of.push_back(s.MetricIndex(ScenarioMetric(scenario.name, std::string(ScenarioOutput(o.metric)))));
      }
    }
    p.objectives.push_back(objective);
  }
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
