#pragma once
// A design study (`halfcar run STUDY.json`): a design (the `vehicle`, `road`, `control` and
// optional `linearization` blocks, inline or merged over a `base` spec) and a `study` block
// saying what to vary, what to measure and how to search. Schema and examples: docs/studies.md.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimization/optimizer.h"
#include "optimization/problem.h"
#include "spec/design_pointer.h"
#include "spec/json_reader.h"
#include "spec/monte_carlo_spec.h"
#include "spec/scenario_metric.h"

namespace halfcar {

enum class StudyKind { kSweep, kOptimize, kPareto };
const char* ToString(StudyKind kind);

// Multi-scenario studies (`study.scenarios`, docs/studies.md): every design is evaluated in
// each scenario, its design merge-patched (RFC 7386) by the scenario's patch. A metric of one
// scenario is /scenarios/<name><output pointer>; an objective or constraint names an output
// pointer and how its values over the scenarios combine.
struct StudyScenario {
  std::string name;          // letters, digits, '_', '-', '.'; not an aggregate's name
  nlohmann::json patch;      // a merge patch over the study's design blocks
  double weight = 1;         // in "weighted": sum_s w_s f_s / sum_s w_s
  nlohmann::json design;     // the study's design with the patch applied (fitted springs inline)
};

enum class ScenarioAggregate {
  kNone,      // no scenarios, or a metric of one scenario (/scenarios/<name>/...)
  kMax,       // the worst case, max_s f_s
  kMean,      // the plain mean over the scenarios
  kWeighted,  // the scenarios' weighted mean
  kEach,      // a constraint: one in every scenario
};
const char* ToString(ScenarioAggregate over);  // "max", "mean", "weighted", "each"


struct StudyVariable {
  std::string path;            // JSON Pointer into the design
  // A field of strings (the ISO 8608 class, the control law; sweeps only): its values are
  // indices into choice->choices.
  const DesignChoiceField* choice = nullptr;
  std::vector<double> values;  // sweep
  double lower = 0, upper = 1, initial = 0.5;  // optimize / pareto, physical units
  VariableScale scale = VariableScale::kLinear;
  // Multi-scenario studies: a value of its own in every scenario (the optimizers see one
  // variable per scenario, /scenarios/<name><path>), else one shared by all; with
  // `schedule_by` (a design field's pointer, "/road/speed") one per value that field takes
  // in the scenarios.
  bool per_scenario = false;
  std::string schedule_by;
};

// A scheduled variable's blocks over the scenarios: the block each scenario takes its value
// from, and each block's name in its column (/scenarios/<name><path>): the scenario's own name,
// or "<field>=<value>" (speed=15) for a variable scheduled by a design field.
struct VariableSchedule {
  std::vector<int> block_of;        // per scenario; empty: shared by all
  std::vector<std::string> blocks;  // block names, in order of their first scenario
};

struct StudyObjective {
  // JSON Pointer into the evaluate output; with scenarios the evaluations' metric: the
  // aggregate's (/scenarios/max/comfort/driver/total_value) or one scenario's.
  std::string metric;
  bool maximize = false;
  // With scenarios: how `output`'s values in the scenarios combine (max, the default, mean or
  // weighted); kNone for a metric of one scenario (/scenarios/<name>/...).
  ScenarioAggregate over = ScenarioAggregate::kNone;
  std::string output;  // the output pointer itself (`metric` without its /scenarios/<name>)
};

// With scenarios a constraint "over": "each" (the default) or "max" is read as one
// constraint per scenario, on /scenarios/<name><output> (max_s f_s <= b is f_s <= b in every
// scenario, and smooth); "mean" and "weighted" as one on the aggregate's metric.
struct StudyConstraint {
  std::string metric;  // as StudyObjective::metric
  std::optional<double> min, max;
  std::optional<double> scale;  // typical magnitude of the metric (default |bound|)
  ScenarioAggregate over = ScenarioAggregate::kNone;  // kMean, kWeighted or kNone
  std::string output;
  size_t index = 0;  // its place in /study/constraints
};

// One plot of a sweep: metric `y` against variable `x`, one curve per value of variable
// `series` (all of its values unless `series_values` picks some; a choice variable's values
// are indices, as the variable's).
struct SweepFigure {
  std::string name;  // file stem of <name>.csv / .gp / .png (or .svg)
  std::string title;
  std::string x, series, y;
  std::vector<double> series_values;
  std::string x_label, y_label, series_label;
  double y_scale = 1;  // plotted value = metric * y_scale (e.g. 1e3 for mm)
};

// optimize: one optimization per value of `path` (e.g. the best controller per speed).
struct ForEach {
  std::string path;
  std::vector<double> values;
};

// The pointer of the actuator law in a study's top-level `monte_carlo` block: a Monte Carlo
// figure's series may vary it (its values "active", "semi_active_clipped").
inline constexpr const char* kActuatorPointer = "/monte_carlo/actuator";

// sweep: Monte Carlo simulation (the top-level `monte_carlo` block's settings) against the
// equivalent-linear rms at every (x, series) pair, one figure per metric; optionally the
// simulated road PSD against its target (paper Fig. 9).
struct MonteCarloFigures {
  std::string x, series;
  std::vector<double> x_values, series_values;
  // A series of strings (a DesignChoiceField, or kActuatorPointer): its values are indices
  // into these.
  std::vector<std::string> series_choices;
  std::vector<SweepFigure> figures;  // name, title, y, labels, y_scale (x/series unused)
  std::string psd_figure;            // file stem of the road PSD figure (empty: none)
};

// The Monte Carlo verification of the designs a study reports (`study.verify`, docs/studies.md):
// each is simulated with the nonlinear model and the same controller, and every objective and
// constraint metric `simulate` gives is compared with its equivalent-linear value.
struct StudyVerify {
  // study.verify.monte_carlo, else the study's top-level monte_carlo block (or the defaults).
  MonteCarloOptions monte_carlo;
  nlohmann::json monte_carlo_block;  // those settings as given ({} for the defaults)
  // A metric agrees when the simulated value lies within `standard_errors` of its standard
  // errors, or within `relative` (a fraction) of the equivalent-linear value.
  double standard_errors = 2;
  double relative = 0.02;
  // optimize and pareto: re-optimize on the equivalent linearization plus the Monte Carlo bias
  // until the simulated objective settles (output space mapping), at most max_iterations
  // times; a Pareto study point by point.
  bool correct = false;
  int max_iterations = 5;
  // The objective and constraint metrics simulate gives, in the study's order (objectives
  // first, each once): those compared.
  std::vector<std::string> metrics;
};

// Most evaluations an optimize or Pareto study may ask for (the optimizers' budgets): its rows
// stay in memory until it ends (about 1 kB each, besides the optimizers' own histories).
inline constexpr size_t kMaxStudyEvaluations = 100000;
// Most designs a sweep may have: its rows go to evaluations.csv and its outputs to the store
// as they come, so its memory does not grow with its designs, but the store takes about 5 kB
// of disk a design (10^6 designs: about 5 GB, and some 10 minutes on 2 cores).
inline constexpr size_t kMaxSweepDesigns = 1000000;

struct StudySpec {
  std::string name;
  StudyKind kind = StudyKind::kSweep;
  nlohmann::json document;   // the study file as given (echoed in summary.json)
  nlohmann::json design;     // merged design blocks (vehicle, road, control[, linearization])
  std::string base_dir;      // relative file references in the design resolve against this
  bool grid = true;          // sweep: full grid of the variables' values, else listed points
  std::vector<StudyScenario> scenarios;  // empty: one design per evaluation
  std::vector<StudyVariable> variables;
  std::vector<StudyObjective> objectives;
  std::vector<StudyConstraint> constraints;
  OptimizerOptions optimizer;
  ParetoOptions pareto;
  bool pareto_plot_all = false;  // the Pareto figure spans every evaluation, infeasible ones too
  std::optional<ForEach> for_each;
  std::vector<SweepFigure> figures;
  std::optional<MonteCarloFigures> monte_carlo;
  MonteCarloOptions monte_carlo_options;  // the top-level `monte_carlo` block
  nlohmann::json monte_carlo_block;       // as given (part of the store key), {} if absent
  std::optional<StudyVerify> verify;
  int threads = 0;           // parallel design evaluations; 0 = all hardware threads
};

// Validates and reads a study document. `base_dir` is the study file's directory (`base`
// and relative files in the design resolve against it). Every error is an InputError naming
// the JSON path (/study/variables/0/path, ...), the value and what is allowed. Metric
// pointers are only checked for syntax here; the runner checks that they resolve to numbers
// in the evaluate output.
StudySpec ParseStudySpec(const nlohmann::json& document, const std::string& base_dir);
StudySpec LoadStudySpec(const std::string& file);

// The design blocks (vehicle, road, control, linearization) of a study document: those of its
// `base` spec (a file relative to `base_dir`) overridden key by key by the study's own (JSON
// merge patch, RFC 7386). Not validated here.
nlohmann::json MergeDesignBlocks(ObjectReader& root, const std::string& base_dir);

// The variables as the optimizers see them (metrics and evaluate are filled by the runner):
// the shared ones in their order, then per scenario its own values of the per_scenario ones.
std::vector<Variable> ToOptimizationVariables(const StudySpec& spec);

// Variable `variable`'s schedule over the study's scenarios.
VariableSchedule ScheduleOf(const StudySpec& spec, size_t variable);

// The metric an objective or constraint names in the evaluations: `metric` itself, or with
// an aggregate /scenarios/<max|mean|weighted><metric>. (An "each" constraint names one
// metric per scenario: ScenarioMetric(name, metric).)
std::string AggregateMetric(const std::string& metric, ScenarioAggregate over);

}  // namespace halfcar
