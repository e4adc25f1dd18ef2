#include "spec/study_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/did_you_mean.h"
#include "base/number_text.h"
#include "solver/output_table.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {

// "(at most N ...)": why a study's evaluations are limited and what to do instead.
std::string EvaluationLimitText(StudyKind kind) {
  if (kind == StudyKind::kSweep) {
    return "(a sweep may have at most " + std::to_string(kMaxSweepDesigns) +
           " designs: its store takes about 5 kB of disk a design; split it into several "
           "studies)";
  }
  return "(a study may ask for at most " + std::to_string(kMaxStudyEvaluations) +
         " evaluations: its rows stay in memory until it ends; split it into several studies)";
}

// The most evaluations the study can ask for: the sweep's designs, or the optimizers' budgets.
double EvaluationsAtMost(const StudySpec& spec) {
  switch (spec.kind) {
    case StudyKind::kSweep: {
      double designs = spec.grid ? 1.0 : static_cast<double>(spec.variables.front().values.size());
      if (spec.grid) {
        for (const auto& v : spec.variables) designs *= static_cast<double>(v.values.size());
      }
      return designs;
    }
    case StudyKind::kOptimize:
      return double(spec.optimizer.max_evaluations) *
             double(spec.for_each ? spec.for_each->values.size() : 1);
    case StudyKind::kPareto:
      return spec.pareto.method == ParetoMethod::kNsga2
                 ? double(spec.pareto.points) * (double(spec.pareto.generations) + 1.0)
                 : double(spec.pareto.points) * double(spec.pareto.optimizer.max_evaluations);
  }
  return 0;
}


const std::vector<std::string> kDesignBlocks = {"vehicle", "road", "control", "health",
                                                 "linearization"};


const nlohmann::json& ArrayAt(ObjectReader& r, std::string_view key, bool allow_empty = false) {
  const nlohmann::json& v = r.Value(key);
  if (!v.is_array() || (!allow_empty && v.empty())) {
    Fail(r.PathOf(key), v, allow_empty ? "an array" : "a non-empty array");
  }
  return v;
}

std::vector<double> NumberArray(ObjectReader& r, std::string_view key) {
  const nlohmann::json& v = ArrayAt(r, key);
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    out.push_back(CheckNumber(v[i], r.PathOf(key) + "/" + std::to_string(i), NumberRule::Any()));
  }
  return out;
}

void CheckMetricSyntax(ObjectReader& r, const std::string& metric) {
  if (metric.empty() || metric.front() != '/') {
    Fail(r.PathOf("metric"), metric,
             "a JSON Pointer into the evaluate output (e.g. /rms/body/heave_acceleration)");
  }
}

// A variable value must give a design the design reader accepts.
void CheckDesignAccepts(const StudySpec& spec, const std::string& pointer, double value,
                        const std::string& where) {
  const nlohmann::json design = ApplyDesignValues(spec.design, {pointer}, {value});
  try {
    ParseDesignSpec(design, spec.base_dir);
  } catch (const InputError& e) {
    Fail(where, DesignValueJson(pointer, value),
         std::string("a value the design accepts at ") + pointer + " (" + e.what() + ")");
  }
}

// What a pointer that names no variable of the design should have been: the closest that
// does, and those beside it ("; did you mean \"/vehicle/front/damping\"? /vehicle/front has
// cg_distance, unsprung_mass, ...").
std::string VariableHint(const nlohmann::json& design, const std::string& path) {
  const std::vector<std::string> known = DesignVariablePointers(design);
  std::string hint;
  if (const std::string guess = DidYouMean(path, known); !guess.empty()) hint += "; " + guess;
  const std::string parent = path.substr(0, path.rfind('/'));
  std::string siblings;
  for (const std::string& k : known) {
    if (parent.empty() || k.rfind(parent + "/", 0) != 0) continue;
    siblings += (siblings.empty() ? "" : ", ") + k.substr(parent.size() + 1);
  }
  if (!siblings.empty()) hint += (hint.empty() ? "; " : " ") + parent + " has " + siblings;
  return hint;
}

// The values of a sweep variable of strings: each one of the field's choices, as its index.
std::vector<double> ChoiceArray(ObjectReader& r, std::string_view key,
                                const std::vector<std::string>& choices) {
  const nlohmann::json& v = ArrayAt(r, key);
  std::string allowed;
  for (const std::string& c : choices) allowed += (allowed.empty() ? "\"" : ", \"") + c + "\"";
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    const auto at = v[i].is_string() ? std::find(choices.begin(), choices.end(), v[i].get<std::string>())
                                     : choices.end();
    if (at == choices.end()) {
      Fail(r.PathOf(key) + "/" + std::to_string(i), v[i], "one of " + allowed);
    }
    out.push_back(static_cast<double>(at - choices.begin()));
  }
  return out;
}

const std::vector<std::string> kAggregateNames = {"max", "mean", "weighted", "each"};

// A scenario's name: a file name part (best_design.<name>.json) and a JSON Pointer token.
bool IsScenarioName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// The patched design must read; an error in a value the patch gives is named at that value
// (/study/scenarios/2/patch/vehicle/sprung_mass), any other as the patched design's.
void CheckScenarioDesign(const nlohmann::json& design, const nlohmann::json& patch,
                         const std::string& where, const std::string& base_dir) {
  try {
    ParseDesignSpec(design, base_dir);
  } catch (const InputError& e) {
    const std::string message = e.what();
    bool in_patch = false;
    if (e.has_pointer() && !e.pointer().empty()) {
      try {
        in_patch = patch.contains(nlohmann::json::json_pointer(e.pointer()));
      } catch (const nlohmann::json::exception&) {
        // A pointer the reader made is well formed; if not, the error is the design's.
      }
    }
    const std::string prefix = e.pointer() + ": ";
    if (in_patch && message.rfind(prefix, 0) == 0) {
      throw InputError::AtPointer(where + "/patch" + e.pointer(), message.substr(prefix.size()));
    }
    throw InputError::AtPointer(where + "/patch", "the study's design with this patch does not read: " + message);
  }
}

std::vector<StudyScenario> ReadScenarios(ObjectReader& s, const StudySpec& spec) {
  std::vector<StudyScenario> out;
  if (!s.Has("scenarios")) return out;
  const nlohmann::json& list = ArrayAt(s, "scenarios");
  if (list.size() > 64) Fail(s.PathOf("scenarios"), list.size(), "at most 64 scenarios");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = s.PathOf("scenarios") + "/" + std::to_string(i);
    ObjectReader r(list[i], where);
    StudyScenario scenario;
    scenario.name = r.String("name");
    if (!IsScenarioName(scenario.name)) {
      Fail(r.PathOf("name"), scenario.name,
           "a name of letters, digits, '_', '-' and '.' (up to 64; it names files and columns)");
    }
    if (std::find(kAggregateNames.begin(), kAggregateNames.end(), scenario.name) != kAggregateNames.end()) {
      Fail(r.PathOf("name"), scenario.name,
           "a name other than max, mean, weighted and each (the aggregates' columns)");
    }
    for (const StudyScenario& other : out) {
      if (other.name == scenario.name) Fail(r.PathOf("name"), scenario.name, "a name no other scenario has");
    }
    const nlohmann::json& patch = r.Value("patch");
    if (!patch.is_object()) Fail(r.PathOf("patch"), patch, "a JSON merge patch over the design (an object)");
    for (const auto& [key, value] : patch.items()) {
      if (std::find(kDesignBlocks.begin(), kDesignBlocks.end(), key) == kDesignBlocks.end()) {
        Fail(r.PathOf("patch") + "/" + key, value,
             "a design block: vehicle, road, control, health or linearization");
      }
    }
    scenario.patch = patch;
    scenario.weight = r.NumberOr("weight", 1.0, NumberRule::Positive());
    r.Finish();
    nlohmann::json design = spec.design;
    design.merge_patch(patch);
    CheckScenarioDesign(design, patch, where, spec.base_dir);
    scenario.design = InlineFittedSprings(design, spec.base_dir);
    out.push_back(std::move(scenario));
  }
  return out;
}

// An objective's or constraint's "over": absent without scenarios and for a metric of one
// scenario; with scenarios `fallback` if not given.
ScenarioAggregate ReadOver(ObjectReader& r, const StudySpec& spec, const std::string& metric,
                           const std::vector<std::string>& allowed, ScenarioAggregate fallback) {
  const bool one = metric.rfind("/scenarios/", 0) == 0;
  if (spec.scenarios.empty() || one) {
    if (r.Has("over")) {
      Fail(r.PathOf("over"), r.Value("over"),
           spec.scenarios.empty()
               ? "no \"over\": the study has no scenarios (/study/scenarios)"
               : "no \"over\" for a metric of one scenario (/scenarios/<name>/...)");
    }
    if (one && spec.scenarios.empty()) {
      Fail(r.PathOf("metric"), metric, "a metric of the evaluate output: the study has no scenarios");
    }
    return ScenarioAggregate::kNone;
  }
  const std::string over = r.ChoiceOr("over", ToString(fallback), allowed);
  for (ScenarioAggregate a : {ScenarioAggregate::kMax, ScenarioAggregate::kMean,
                              ScenarioAggregate::kWeighted, ScenarioAggregate::kEach}) {
    if (over == ToString(a)) return a;
  }
  return fallback;
}

StudyVariable ReadVariable(ObjectReader r, const StudySpec& spec) {
  StudyVariable v;
  v.path = r.String("path");
  if (const nlohmann::json* schedule = r.Find("per_scenario")) {
    const std::string allowed =
        "true, false or the JSON Pointer of a design field the scenarios set (\"/road/speed\": "
        "one value per speed)";
    if (schedule->is_boolean()) {
      v.per_scenario = schedule->get<bool>();
    } else if (schedule->is_string() && !schedule->get<std::string>().empty() &&
               schedule->get<std::string>().front() == '/') {
      v.per_scenario = true;
      v.schedule_by = schedule->get<std::string>();
    } else {
      Fail(r.PathOf("per_scenario"), *schedule, allowed);
    }
    if (v.per_scenario && spec.scenarios.empty()) {
      Fail(r.PathOf("per_scenario"), *schedule, "false: the study has no scenarios (/study/scenarios)");
    }
    for (size_t k = 0; k < spec.scenarios.size() && !v.schedule_by.empty(); ++k) {
      bool has = false;
      try {
        const nlohmann::json& at = spec.scenarios[k].design.at(nlohmann::json::json_pointer(v.schedule_by));
        has = at.is_number() || at.is_string();
      } catch (const nlohmann::json::exception&) {
      }
      if (!has) {
        Fail(r.PathOf("per_scenario"), *schedule,
             allowed + "; scenario " + spec.scenarios[k].name + "'s design has no number or text there");
      }
    }
  }
  v.choice = DesignChoiceAt(v.path);
  if (v.choice && spec.kind != StudyKind::kSweep) {
    Fail(r.PathOf("path"), v.path,
         "a numeric field of the design: a field of strings (/road/iso8608_class, "
         "/control/law) can be a sweep variable, not an optimization's");
  }
  const std::string problem = v.choice ? "" : CheckVariablePointer(spec.design, v.path, OptionalDesignObjects());
  if (!problem.empty()) Fail(r.PathOf("path"), v.path, problem + VariableHint(spec.design, v.path));
  // An unknown key (a typo in the pointer) is rejected by the design reader.
  const auto current = ReadMetric(spec.design, v.path);
  if (!v.choice) {
    const nlohmann::json probe =
        ApplyVariables(spec.design, {v.path}, {current.value_or(0.0)});
    try {
      ParseDesignSpec(probe, spec.base_dir);
    } catch (const InputError& e) {
      const std::string message = e.what();
      if (message.find("unknown key") != std::string::npos) {
        Fail(r.PathOf("path"), v.path,
             "a pointer to a numeric field of the design" + VariableHint(spec.design, v.path));
      }
    }
  }
  if (v.choice) {
    v.values = ChoiceArray(r, "values", v.choice->choices);
    for (size_t i = 0; i < v.values.size(); ++i) {
      CheckDesignAccepts(spec, v.path, v.values[i], r.PathOf("values") + "/" + std::to_string(i));
    }
  } else if (spec.kind == StudyKind::kSweep) {
    v.values = NumberArray(r, "values");
    if (v.values.size() > kMaxSweepDesigns) {
      throw AtPath(r.PathOf("values"), std::to_string(v.values.size()) + " values are too many " +
                                           EvaluationLimitText(spec.kind));
    }
    for (size_t i = 0; i < v.values.size(); ++i) {
      CheckDesignAccepts(spec, v.path, v.values[i], r.PathOf("values") + "/" + std::to_string(i));
    }
  } else {
    const std::string scale = r.ChoiceOr("scale", "linear", {"linear", "log"});
    v.scale = scale == "log" ? VariableScale::kLog
                             : VariableScale::kLinear;
    const NumberRule rule = v.scale == VariableScale::kLog ? NumberRule::Positive()
                                                                          : NumberRule::Any();
    v.lower = r.Number("lower", rule);
    v.upper = r.Number("upper", rule);
    if (!(v.lower < v.upper)) {
      Fail(r.path(), {{"lower", v.lower}, {"upper", v.upper}}, "lower < upper");
    }
    const double middle = v.scale == VariableScale::kLog
                              ? std::sqrt(v.lower * v.upper)
                              : 0.5 * (v.lower + v.upper);
    const double fallback = current && *current >= v.lower && *current <= v.upper ? *current : middle;
    v.initial = r.NumberOr("initial", fallback, NumberRule::Closed(v.lower, v.upper));
    CheckDesignAccepts(spec, v.path, v.lower, r.PathOf("lower"));
    CheckDesignAccepts(spec, v.path, v.upper, r.PathOf("upper"));
  }
  r.Finish();
  return v;
}

OptimizerOptions ReadOptimizer(ObjectReader r) {
  OptimizerOptions o;
  o.library = r.ChoiceOr("library", o.library, OptimizerLibraries());
  if (o.TakesAlgorithm()) o.algorithm = r.StringOr("algorithm", o.AlgorithmName());
  o.relative_tolerance = r.NumberOr("relative_tolerance", o.relative_tolerance);
  o.constraint_tolerance = r.NumberOr("constraint_tolerance", o.constraint_tolerance);
  o.max_evaluations = r.IntegerOr("max_evaluations", o.max_evaluations);
  o.max_time = r.NumberOr("max_time", o.max_time);
  o.starts = r.IntegerOr("starts", o.starts);
  const int seed = r.IntegerOr("seed", 1);
  o.seed = seed < 0 ? ~0u : static_cast<unsigned>(seed);
  o.gradient = r.ChoiceOr("gradient", "exact", {"exact", "finite_difference"}) == "exact"
                   ? GradientMethod::kExact
                   : GradientMethod::kFiniteDifference;
  o.verbose = r.BooleanOr("verbose", o.verbose);
  r.Finish();
  if (std::string why; !o.IsValid(&why)) r.Reject(why);
  return o;
}

// `plot_all`: the Pareto figure's axes span every evaluation, not the feasible ones.
ParetoOptions ReadPareto(ObjectReader r, bool* plot_all) {
  ParetoOptions p;
  *plot_all = r.ChoiceOr("plot_range", "feasible", {"feasible", "all"}) == "all";
  const std::string method =
      r.ChoiceOr("method", "epsilon_constraint", {"epsilon_constraint", "weighted_sum", "nsga2"});
  p.method = method == "epsilon_constraint" ? ParetoMethod::kEpsilonConstraint
             : method == "weighted_sum"     ? ParetoMethod::kWeightedSum
                                            : ParetoMethod::kNsga2;
  p.points = r.IntegerOr("points", p.points);
  const int seed = r.IntegerOr("seed", 1);
  p.seed = seed < 0 ? ~0u : static_cast<unsigned>(seed);
  p.generations = r.IntegerOr("generations", p.generations);
  r.Finish();
  if (std::string why; !p.IsValid(&why) && why.rfind("optimizer/", 0) != 0) r.Reject(why);
  return p;
}

bool IsVariable(const std::vector<StudyVariable>& variables, const std::string& path) {
  return std::any_of(variables.begin(), variables.end(),
                     [&](const StudyVariable& v) { return v.path == path; });
}

SweepFigure ReadFigure(ObjectReader r, const StudySpec& spec) {
  SweepFigure f;
  f.name = r.String("name");
  if (f.name.empty() || f.name.find_first_of("/\\ ") != std::string::npos) {
    Fail(r.PathOf("name"), f.name, "a file name stem without spaces or slashes");
  }
  f.title = r.StringOr("title", f.name);
  f.x = r.String("x");
  if (!IsVariable(spec.variables, f.x)) Fail(r.PathOf("x"), f.x, "the path of one of the study's variables");
  if (DesignChoiceAt(f.x)) {
    Fail(r.PathOf("x"), f.x, "a numeric variable (a variable of strings can be the series)");
  }
  f.series = r.StringOr("series", "");
  if (!f.series.empty() && (!IsVariable(spec.variables, f.series) || f.series == f.x)) {
    Fail(r.PathOf("series"), f.series, "the path of another of the study's variables");
  }
  if (r.Has("series_values")) {
    if (f.series.empty()) Fail(r.PathOf("series_values"), r.Value("series_values"), "no series_values without a series");
    const DesignChoiceField* choice = DesignChoiceAt(f.series);
    f.series_values = choice ? ChoiceArray(r, "series_values", choice->choices)
                             : NumberArray(r, "series_values");
    const auto& all = std::find_if(spec.variables.begin(), spec.variables.end(),
                                   [&](const StudyVariable& v) { return v.path == f.series; })
                          ->values;
    for (size_t i = 0; i < f.series_values.size(); ++i) {
      if (std::find(all.begin(), all.end(), f.series_values[i]) == all.end()) {
        Fail(r.PathOf("series_values") + "/" + std::to_string(i),
             DesignValueJson(f.series, f.series_values[i]),
             "one of the values of the study variable " + f.series);
      }
    }
  }
  f.y = r.String("y");
  if (f.y.empty() || f.y.front() != '/') {
    Fail(r.PathOf("y"), f.y, "a JSON Pointer into the evaluate output");
  }
  f.x_label = r.StringOr("x_label", f.x);
  f.y_label = r.StringOr("y_label", f.y);
  f.series_label = r.StringOr("series_label", f.series);
  f.y_scale = r.NumberOr("y_scale", 1.0, NumberRule::Positive());
  r.Finish();
  return f;
}

std::string ReadName(ObjectReader& root) {
  const std::string name = root.String("name");
  if (name.empty() || name.find_first_of("/\\") != std::string::npos) {
    Fail("/name", name, "a non-empty name without slashes (it names the output folder)");
  }
  return name;
}


StudyKind ReadKind(ObjectReader& s) {
  const std::string kind = s.Choice("kind", {"sweep", "optimize", "pareto"});
  return kind == "sweep" ? StudyKind::kSweep
         : kind == "optimize" ? StudyKind::kOptimize : StudyKind::kPareto;
}

int ReadThreads(ObjectReader& s, int fallback) {
  return s.IntegerOr("threads", fallback, NumberRule::Count(0, 256));
}

// Reads against spec.design, spec.base_dir and spec.kind.
std::vector<StudyVariable> ReadVariables(ObjectReader& s, const StudySpec& spec) {
  std::vector<StudyVariable> variables;
  const nlohmann::json& vars = ArrayAt(s, "variables");
  for (size_t i = 0; i < vars.size(); ++i) {
    const std::string where = s.PathOf("variables") + "/" + std::to_string(i);
    StudyVariable v = ReadVariable(ObjectReader(vars[i], where), spec);
    if (IsVariable(variables, v.path)) Fail(where + "/path", v.path, "a path not already varied");
    const bool road = v.path == "/road/roughness" || v.path == "/road/iso8608_class";
    if (road && (IsVariable(variables, "/road/roughness") || IsVariable(variables, "/road/iso8608_class"))) {
      Fail(where + "/path", v.path,
           "one of /road/roughness and /road/iso8608_class: the road takes one of the two");
    }
    variables.push_back(std::move(v));
  }
  return variables;
}

// Sweep mode: true for the full grid of the variables' values, false for listed points
// (the i-th values of all variables), which needs equally many values per variable.
bool ReadSweepGrid(ObjectReader& s, const std::vector<StudyVariable>& variables) {
  const bool grid = s.ChoiceOr("mode", "grid", {"grid", "points"}) == "grid";
  if (!grid) {
    for (size_t i = 1; i < variables.size(); ++i) {
      if (variables[i].values.size() != variables[0].values.size()) {
        Fail(s.PathOf("variables") + "/" + std::to_string(i) + "/values",
                 variables[i].values.size(),
                 "as many values as /study/variables/0/values (" +
                     std::to_string(variables[0].values.size()) + ") in mode \"points\"");
      }
    }
  }
  return grid;
}

// As many objectives as `kind` needs: one to optimize, two or three for a Pareto front.
std::vector<StudyObjective> ReadObjectives(ObjectReader& s, const StudySpec& spec) {
  const StudyKind kind = spec.kind;
  std::vector<StudyObjective> out;
  if (const nlohmann::json* objectives = s.Find("objectives")) {
    const std::string path = s.PathOf("objectives");
    if (!objectives->is_array()) Fail(path, *objectives, "an array");
    for (size_t i = 0; i < objectives->size(); ++i) {
      ObjectReader o((*objectives)[i], path + "/" + std::to_string(i));
      StudyObjective objective;
      objective.metric = o.String("metric");
      CheckMetricSyntax(o, objective.metric);
      objective.maximize = o.ChoiceOr("sense", "min", {"min", "max"}) == "max";
      objective.over = ReadOver(o, spec, objective.metric, {"max", "mean", "weighted"},
                                ScenarioAggregate::kMax);
      if (objective.over == ScenarioAggregate::kMax && objective.maximize) {
        Fail(o.PathOf("over"), "max", "mean or weighted for an objective to maximize (the worst "
                                      "case of a maximized metric is its min)");
      }
      objective.output = std::string(ScenarioOutput(objective.metric));
      objective.metric = AggregateMetric(objective.metric, objective.over);
      o.Finish();
      out.push_back(objective);
    }
  }
  const size_t need_min = kind == StudyKind::kOptimize ? 1 : kind == StudyKind::kPareto ? 2 : 0;
  const size_t need_max = kind == StudyKind::kOptimize ? 1 : kind == StudyKind::kPareto ? 3 : 1000;
  if (out.size() < need_min || out.size() > need_max) {
    Fail(s.PathOf("objectives"), out.size(),
             kind == StudyKind::kOptimize ? "exactly one objective for kind \"optimize\""
                                          : "two or three objectives for kind \"pareto\"");
  }
  return out;
}

std::vector<StudyConstraint> ReadConstraints(ObjectReader& s, const StudySpec& spec) {
  std::vector<StudyConstraint> out;
  if (const nlohmann::json* constraints = s.Find("constraints")) {
    const std::string path = s.PathOf("constraints");
    if (!constraints->is_array()) Fail(path, *constraints, "an array");
    for (size_t i = 0; i < constraints->size(); ++i) {
      ObjectReader c((*constraints)[i], path + "/" + std::to_string(i));
      StudyConstraint constraint;
      constraint.metric = c.String("metric");
      CheckMetricSyntax(c, constraint.metric);
      if (c.Has("min")) constraint.min = c.Number("min", NumberRule::Any());
      if (c.Has("max")) constraint.max = c.Number("max", NumberRule::Any());
      if (c.Has("scale")) constraint.scale = c.Number("scale", NumberRule::Positive());
      constraint.over = ReadOver(c, spec, constraint.metric, kAggregateNames, ScenarioAggregate::kEach);
      if (constraint.over == ScenarioAggregate::kMax && constraint.min) {
        Fail(c.PathOf("over"), "max",
             "each, mean or weighted for a constraint with a min (the max of the scenarios' "
             "values above a bound is not what a lower bound asks)");
      }
      if (!constraint.min && !constraint.max) {
        Fail(c.path(), (*constraints)[i], "a constraint with \"min\", \"max\" or both");
      }
      if (constraint.min && constraint.max && !(*constraint.min <= *constraint.max)) {
        Fail(c.path(), {{"min", *constraint.min}, {"max", *constraint.max}}, "min <= max");
      }
      c.Finish();
      constraint.index = i;
      constraint.output = std::string(ScenarioOutput(constraint.metric));
      if (constraint.over == ScenarioAggregate::kEach || constraint.over == ScenarioAggregate::kMax) {
        for (const StudyScenario& scenario : spec.scenarios) {
          StudyConstraint one = constraint;
          one.metric = ScenarioMetric(scenario.name, constraint.output);
          one.over = ScenarioAggregate::kNone;
          out.push_back(one);
        }
        continue;
      }
      constraint.metric = AggregateMetric(constraint.metric, constraint.over);
      out.push_back(constraint);
    }
  }
  return out;
}

struct SearchOptions {
  OptimizerOptions optimizer;
  ParetoOptions pareto;
  bool pareto_plot_all = false;
};

// optimize and pareto: the optimizer settings; pareto also the front's, which carry a copy
// of the optimizer's.
SearchOptions ReadSearch(ObjectReader& s, StudyKind kind) {
  SearchOptions out;
  if (kind != StudyKind::kSweep) {
    if (s.Has("optimizer")) out.optimizer = ReadOptimizer(s.Object("optimizer"));
  }
  if (kind == StudyKind::kPareto) {
    if (s.Has("pareto")) out.pareto = ReadPareto(s.Object("pareto"), &out.pareto_plot_all);
    out.pareto.optimizer = out.optimizer;
  }
  return out;
}

// optimize: the optional for_each block.
std::optional<ForEach> ReadForEach(ObjectReader& s, const StudySpec& spec) {
  if (!s.Has("for_each")) return std::nullopt;
  ObjectReader f = s.Object("for_each");
  ForEach each;
  each.path = f.String("path");
  const std::string problem = CheckVariablePointer(spec.design, each.path, OptionalDesignObjects());
  if (!problem.empty()) Fail(f.PathOf("path"), each.path, problem + VariableHint(spec.design, each.path));
  if (IsVariable(spec.variables, each.path)) Fail(f.PathOf("path"), each.path, "a path that is not also a variable");
  each.values = NumberArray(f, "values");
  for (size_t i = 0; i < each.values.size(); ++i) {
    CheckDesignAccepts(spec, each.path, each.values[i], f.PathOf("values") + "/" + std::to_string(i));
  }
  f.Finish();
  return each;
}

// The optional verify block (StudyVerify), read against the study's kind and metrics.
std::optional<StudyVerify> ReadVerify(ObjectReader& s, const StudySpec& spec) {
  if (!s.Has("verify")) return std::nullopt;
  ObjectReader v = s.Object("verify");
  StudyVerify out;
  if (const nlohmann::json* block = v.Find("monte_carlo")) {
    ObjectReader reader(*block, v.PathOf("monte_carlo"));
    out.monte_carlo = ReadMonteCarloOptions(reader);
    out.monte_carlo_block = *block;
  } else {
    out.monte_carlo = spec.monte_carlo_options;
    out.monte_carlo_block = spec.monte_carlo_block;
  }
  if (v.Has("tolerance")) {
    ObjectReader t = v.Object("tolerance");
    out.standard_errors = t.NumberOr("standard_errors", out.standard_errors, NumberRule::Positive());
    out.relative = t.NumberOr("relative", out.relative, NumberRule::Closed(0, 1));
    t.Finish();
  }
  out.correct = v.BooleanOr("correct", false);
  if (out.correct && spec.kind == StudyKind::kSweep) {
    Fail(v.PathOf("correct"), true,
         "false for kind \"sweep\" (the correction re-optimizes on the Monte Carlo bias: kinds "
         "\"optimize\" and \"pareto\")");
  }
  out.max_iterations = v.IntegerOr("max_iterations", out.max_iterations, NumberRule::Count(1, 50));
  v.Finish();
  // The metrics simulate gives: the response outputs it marks.
  std::vector<std::string> all;
  // With scenarios: the outputs, each simulated in every scenario.
  for (const auto& o : spec.objectives) all.push_back(std::string(ScenarioOutput(o.metric)));
  for (const auto& c : spec.constraints) all.push_back(std::string(ScenarioOutput(c.metric)));
  for (const std::string& m : all) {
    const std::optional<OutputMatch> match = MatchOutput(m);
    const bool simulated = match && match->declaration->group == OutputGroup::kResponse &&
                           (match->declaration->commands & kSimulate) != 0 &&
                           match->declaration->kind == OutputKind::kNumber;
    if (simulated && std::find(out.metrics.begin(), out.metrics.end(), m) == out.metrics.end()) {
      out.metrics.push_back(m);
    }
  }
  if (spec.kind == StudyKind::kSweep && spec.objectives.empty()) {
    throw AtPath(s.PathOf("verify"),
                 "a sweep without objectives reports no design to verify (a sweep's reported "
                 "design is its best point, which needs an objective)");
  }
  if (out.metrics.empty()) {
    throw AtPath(s.PathOf("verify"),
                 "no objective or constraint metric of the study is one `simulate` gives (the "
                 "response outputs: rms, comfort, road_holding, working_space, health; "
                 "`halfcar outputs` marks them), so there is nothing to verify");
  }
  return out;
}

// sweep: the optional figures, with distinct names.
std::vector<SweepFigure> ReadFigures(ObjectReader& s, const StudySpec& spec) {
  std::vector<SweepFigure> out;
  if (!s.Has("figures")) return out;
  const nlohmann::json& figures = ArrayAt(s, "figures");
  for (size_t i = 0; i < figures.size(); ++i) {
    const std::string where = s.PathOf("figures") + "/" + std::to_string(i);
    out.push_back(ReadFigure(ObjectReader(figures[i], where), spec));
    for (size_t j = 0; j + 1 < out.size(); ++j) {
      if (out[j].name == out.back().name) {
        Fail(where + "/name", out.back().name, "a name no other figure has");
      }
    }
  }
  return out;
}

// One figure of the study's monte_carlo block (x and series are the block's).
SweepFigure ReadMonteCarloFigure(ObjectReader f, const MonteCarloFigures& mc) {
  SweepFigure fig;
  fig.name = f.String("name");
  fig.title = f.StringOr("title", fig.name);
  fig.y = f.String("y");
  if (fig.y.rfind("/rms/", 0) != 0) {
    Fail(f.PathOf("y"), fig.y, "a JSON Pointer into the rms tree (e.g. /rms/front/suspension_stroke)");
  }
  fig.x_label = f.StringOr("x_label", mc.x);
  fig.y_label = f.StringOr("y_label", fig.y);
  fig.series_label = f.StringOr("series_label", mc.series);
  fig.y_scale = f.NumberOr("y_scale", 1.0, NumberRule::Positive());
  f.Finish();
  return fig;
}

// sweep: the optional monte_carlo block of the study (its figures, not the simulation
// settings, which are the top-level monte_carlo block).
std::optional<MonteCarloFigures> ReadMonteCarloFigures(ObjectReader& s, const StudySpec& spec) {
  if (!s.Has("monte_carlo")) return std::nullopt;
  ObjectReader m = s.Object("monte_carlo");
  MonteCarloFigures mc;
  mc.x = m.String("x");
  if (DesignChoiceAt(mc.x) || mc.x == kActuatorPointer) {
    Fail(m.PathOf("x"), mc.x, "a numeric field of the design (a field of strings can be the series)");
  }
  if (const std::string problem = CheckVariablePointer(spec.design, mc.x, OptionalDesignObjects()); !problem.empty()) {
    Fail(m.PathOf("x"), mc.x, problem + VariableHint(spec.design, mc.x));
  }
  mc.series = m.String("series");
  const DesignChoiceField* choice = DesignChoiceAt(mc.series);
  const bool actuator = mc.series == kActuatorPointer;
  if (choice) mc.series_choices = choice->choices;
  if (actuator) mc.series_choices = {"active", "semi_active_clipped"};
  if (mc.series_choices.empty()) {
    if (const std::string problem = CheckVariablePointer(spec.design, mc.series, OptionalDesignObjects()); !problem.empty()) {
      Fail(m.PathOf("series"), mc.series,
           problem + " (or " + kActuatorPointer + ")" + VariableHint(spec.design, mc.series));
    }
  }
  if (mc.x == mc.series) Fail(m.PathOf("series"), mc.series, "a path other than x");
  mc.x_values = NumberArray(m, "x_values");
  mc.series_values = mc.series_choices.empty() ? NumberArray(m, "series_values")
                                               : ChoiceArray(m, "series_values", mc.series_choices);
  for (size_t i = 0; i < mc.x_values.size(); ++i) {
    CheckDesignAccepts(spec, mc.x, mc.x_values[i], m.PathOf("x_values") + "/" + std::to_string(i));
  }
  for (size_t i = 0; i < mc.series_values.size() && !actuator; ++i) {
    CheckDesignAccepts(spec, mc.series, mc.series_values[i],
                       m.PathOf("series_values") + "/" + std::to_string(i));
  }
  const nlohmann::json& figures = ArrayAt(m, "figures");
  for (size_t i = 0; i < figures.size(); ++i) {
    mc.figures.push_back(
        ReadMonteCarloFigure(ObjectReader(figures[i], m.PathOf("figures") + "/" + std::to_string(i)), mc));
  }
  mc.psd_figure = m.StringOr("psd_figure", "");
  m.Finish();
  return mc;
}

// Each figure's files are named after it (NAME.csv, NAME.gp, NAME.png or NAME.svg; a Monte
// Carlo figure also NAME_2se.csv; the road PSD figure NAME.csv and NAME.png or .svg): two outputs of one file name
// would overwrite each other, and the figures, drawn side by side, would race for the files.
void CheckFigureFileNames(const ObjectReader& s, const StudySpec& spec) {
  std::map<std::string, std::string> taken = {{"evaluations", "the study's evaluations.csv"}};
  auto claim = [&](const std::string& stem, const std::string& path, const std::string& name) {
    const auto [it, fresh] = taken.emplace(stem, path);
    if (!fresh) {
      Fail(path, name, "a name whose files no other output has (" + stem + ".csv is also " +
                           it->second + "'s)");
    }
  };
  for (size_t i = 0; i < spec.figures.size(); ++i) {
    const std::string& name = spec.figures[i].name;
    claim(name, s.PathOf("figures") + "/" + std::to_string(i) + "/name", name);
  }
  if (!spec.monte_carlo) return;
  const std::string mc = s.PathOf("monte_carlo");
  for (size_t i = 0; i < spec.monte_carlo->figures.size(); ++i) {
    const std::string& name = spec.monte_carlo->figures[i].name;
    const std::string path = mc + "/figures/" + std::to_string(i) + "/name";
    claim(name, path, name);
    claim(name + "_2se", path, name);
  }
  const std::string& psd = spec.monte_carlo->psd_figure;
  if (!psd.empty()) claim(psd, mc + "/psd_figure", psd);
}

}  // namespace

const char* ToString(StudyKind kind) {
  switch (kind) {
    case StudyKind::kSweep: return "sweep";
    case StudyKind::kOptimize: return "optimize";
    case StudyKind::kPareto: return "pareto";
  }
  return "?";
}

namespace {

// What multi-scenario studies do not do (yet): each a clear error, never a silent single
// scenario.
void CheckScenarioSupport(const ObjectReader& s, const StudySpec& spec) {
  if (spec.scenarios.empty()) return;
  const auto refuse = [&](const std::string& key, const std::string& why) {
    throw AtPath(s.PathOf(key), why + " (/study/scenarios); run one study per scenario instead");
  };
  if (spec.kind == StudyKind::kSweep) refuse("kind", "kind \"sweep\" takes no scenarios: optimize and pareto do");
  if (spec.for_each) refuse("for_each", "for_each and scenarios do not combine: schedule the variables with \"per_scenario\"");
  if (spec.kind == StudyKind::kPareto && spec.pareto.method == ParetoMethod::kWeightedSum) {
    for (const StudyObjective& o : spec.objectives) {
      if (o.over == ScenarioAggregate::kMax) {
        refuse("pareto", "a weighted-sum front of a worst case (\"over\": \"max\") is not available: "
                         "use \"method\": \"epsilon_constraint\" or \"nsga2\"");
      }
    }
  }
}

}  // namespace

nlohmann::json MergeDesignBlocks(ObjectReader& root, const std::string& base_dir) {
  namespace fs = std::filesystem;
  nlohmann::json design = nlohmann::json::object();
  if (root.Has("base")) {
    const std::string base = root.String("base");
    const fs::path file = ResolveSpecPath(base, base_dir);
    if (!IsRegularFile(file.string())) {
      Fail("/base", base, "a design spec file relative to the study; " + file.string() +
                                  " does not exist");
    }
    const nlohmann::json base_spec = ReadJsonFile(file.string());
    if (!base_spec.is_object()) Fail("/base", base, "a file holding a JSON object");
    for (const auto& block : kDesignBlocks) {
      if (base_spec.contains(block)) design[block] = base_spec[block];
    }
  }
  for (const auto& block : kDesignBlocks) {
    if (const nlohmann::json* own = root.Find(block)) {
      if (!design.contains(block)) design[block] = nlohmann::json::object();
      design[block].merge_patch(*own);
    }
  }
  return design;
}

StudySpec ParseStudySpec(const nlohmann::json& document, const std::string& base_dir) {
  StudySpec spec;
  spec.document = document;
  spec.base_dir = base_dir;
  ObjectReader root(document, "");
  spec.name = ReadName(root);
  root.Find("description");
  // Validated after the top-level monte_carlo block, whose errors come first.
  spec.design = MergeDesignBlocks(root, base_dir);
  spec.monte_carlo_options = ReadMonteCarloBlock(root);
  spec.monte_carlo_block = document.contains("monte_carlo") ? document["monte_carlo"] : nlohmann::json::object();
  ParseDesignSpec(spec.design, base_dir);  // the design itself must be valid
  // Its fitted springs inline: every design document the study writes (best_design.json, the
  // summary's designs) is then complete wherever it lands, and the store keys hold the
  // spring's values, not the name of a file that may change.
  spec.design = InlineFittedSprings(spec.design, base_dir);

  // The readers below see the parts read before them (design, kind, variables) in `spec`.
  ObjectReader s = root.Object("study");
  spec.kind = ReadKind(s);
  spec.threads = ReadThreads(s, spec.threads);
  spec.scenarios = ReadScenarios(s, spec);
  spec.variables = ReadVariables(s, spec);
  if (spec.kind == StudyKind::kSweep) spec.grid = ReadSweepGrid(s, spec.variables);
  spec.objectives = ReadObjectives(s, spec);
  spec.constraints = ReadConstraints(s, spec);
  const SearchOptions search = ReadSearch(s, spec.kind);
  spec.optimizer = search.optimizer;
  spec.pareto = search.pareto;
  spec.pareto_plot_all = search.pareto_plot_all;
  if (spec.kind == StudyKind::kOptimize) spec.for_each = ReadForEach(s, spec);
  CheckScenarioSupport(s, spec);
  spec.verify = ReadVerify(s, spec);
  if (!spec.scenarios.empty() && spec.verify && spec.verify->correct) {
    throw AtPath(s.PathOf("verify") + "/correct",
                 "true is not allowed with scenarios (/study/scenarios): the Monte Carlo correction "
                 "of a multi-scenario optimum is not available; verify it without correct");
  }
  if (spec.kind == StudyKind::kSweep) {
    spec.figures = ReadFigures(s, spec);
    spec.monte_carlo = ReadMonteCarloFigures(s, spec);
    CheckFigureFileNames(s, spec);
  }
  s.Finish();
  root.Finish();
  const size_t limit = spec.kind == StudyKind::kSweep ? kMaxSweepDesigns : kMaxStudyEvaluations;
  if (const double n = EvaluationsAtMost(spec); n > double(limit)) {
    std::ostringstream count;
    count << std::setprecision(6) << n;
    throw AtPath("/study", "up to " + count.str() + " evaluations are too many " +
                               EvaluationLimitText(spec.kind));
  }
  return spec;
}

StudySpec LoadStudySpec(const std::string& file) {
  const nlohmann::json document = ReadJsonFile(file);
  return ParseStudySpec(document, std::filesystem::path(file).parent_path().string());
}

VariableSchedule ScheduleOf(const StudySpec& spec, size_t variable) {
  const StudyVariable& v = spec.variables.at(variable);
  VariableSchedule out;
  if (!v.per_scenario) return out;
  const std::string field = v.schedule_by.substr(v.schedule_by.rfind('/') + 1);
  for (const StudyScenario& scenario : spec.scenarios) {
    std::string name = scenario.name;
    if (!v.schedule_by.empty()) {
      const nlohmann::json& at = scenario.design.at(nlohmann::json::json_pointer(v.schedule_by));
      name = field + "=" + (at.is_string() ? at.get<std::string>() : FormatNumber(at.get<double>()));
    }
    const auto known = std::find(out.blocks.begin(), out.blocks.end(), name);
    out.block_of.push_back(static_cast<int>(known - out.blocks.begin()));
    if (known == out.blocks.end()) out.blocks.push_back(name);
  }
  return out;
}

std::vector<Variable> ToOptimizationVariables(const StudySpec& spec) {
  std::vector<Variable> out;
  for (const auto& v : spec.variables) {
    if (!v.per_scenario) out.push_back({v.path, v.lower, v.upper, v.initial, v.scale});
  }
  // Scenario after scenario, the blocks that scenario opens (every one per_scenario: true).
  std::vector<VariableSchedule> schedules;
  for (size_t j = 0; j < spec.variables.size(); ++j) schedules.push_back(ScheduleOf(spec, j));
  std::vector<std::vector<bool>> opened(spec.variables.size());
  for (size_t k = 0; k < spec.scenarios.size(); ++k) {
    for (size_t j = 0; j < spec.variables.size(); ++j) {
      const StudyVariable& v = spec.variables[j];
      if (!v.per_scenario) continue;
      const auto b = static_cast<size_t>(schedules[j].block_of[k]);
      opened[j].resize(schedules[j].blocks.size(), false);
      if (opened[j][b]) continue;
      opened[j][b] = true;
      out.push_back({ScenarioMetric(schedules[j].blocks[b], v.path), v.lower, v.upper, v.initial, v.scale});
    }
  }
  return out;
}

const char* ToString(ScenarioAggregate over) {
  switch (over) {
    case ScenarioAggregate::kNone: return "none";
    case ScenarioAggregate::kMax: return "max";
    case ScenarioAggregate::kMean: return "mean";
    case ScenarioAggregate::kWeighted: return "weighted";
    case ScenarioAggregate::kEach: return "each";
  }
  return "?";
}

std::string AggregateMetric(const std::string& metric, ScenarioAggregate over) {
  if (over == ScenarioAggregate::kNone || over == ScenarioAggregate::kEach) return metric;
  return ScenarioMetric(ToString(over), metric);
}

}  // namespace halfcar
