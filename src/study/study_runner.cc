#include "study/study_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "base/errors.h"
#include "base/atomic_file.h"
#include "spec/json_reader.h"
#include "optimization/optimizer.h"
#include "report/csv_table.h"
#include "study/design_evaluator.h"
#include "study/evaluation_store.h"
#include "spec/json_pointer.h"
#include "study/monte_carlo_figures.h"
#include "report/plots.h"
#include "study/progress.h"
#include "study/sweep.h"
#include "base/version.h"

namespace halfcar {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Context {
  const StudySpec& spec;
  const RunOptions& options;
  fs::path dir;
  DesignEvaluator& evaluator;
  EvaluationStore& store;
  Problem problem;
  RunResult result;

  std::string File(const std::string& name) const { return (dir / name).string(); }
  void Plot(const PlotSpec& plot, const std::string& png) {
    if (!options.plots) return;
    const PlotOutcome outcome = WritePlot(plot, File(png));
    if (!outcome.written) result.warnings.push_back(outcome.message);
  }
};

int MetricIndex(const std::vector<std::string>& names, const std::string& metric) {
  return static_cast<int>(std::find(names.begin(), names.end(), metric) - names.begin());
}

// "/control/preview_distance" -> "control_preview_distance" (for file names).
std::string Stem(const std::string& pointer) {
  std::string out;
  for (char c : pointer) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    if (keep) out += c;
    else if (!out.empty() && out.back() != '_') out += '_';
  }
  while (!out.empty() && out.front() == '_') out.erase(out.begin());
  return out.empty() ? "variable" : out;
}

// The evaluate output of the first design resolves every metric the study names.
nlohmann::json CheckMetrics(const StudySpec& spec, DesignEvaluator& evaluator,
                            const std::vector<double>& first) {
  const DesignOutcome probe = evaluator.EvaluateDesign(first);
  if (!probe.ok) {
    throw SolverError("the study's first design cannot be evaluated, so its metrics cannot be "
                      "checked: " + probe.reason);
  }
  const std::string expected =
      "a JSON Pointer to a number in the evaluate output (e.g. /rms/body/heave_acceleration, "
      "/rms/front/tyre_deflection, /performance_index)";
  for (size_t i = 0; i < spec.objectives.size(); ++i) {
    if (!ReadMetric(probe.output, spec.objectives[i].metric)) {
      Fail("/study/objectives/" + std::to_string(i) + "/metric", spec.objectives[i].metric,
               expected);
    }
  }
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    if (!ReadMetric(probe.output, spec.constraints[i].metric)) {
      Fail("/study/constraints/" + std::to_string(i) + "/metric",
               spec.constraints[i].metric, expected);
    }
  }
  for (size_t i = 0; i < spec.figures.size(); ++i) {
    if (!ReadMetric(probe.output, spec.figures[i].y)) {
      Fail("/study/figures/" + std::to_string(i) + "/y", spec.figures[i].y, expected);
    }
  }
  for (size_t i = 0; spec.monte_carlo && i < spec.monte_carlo->figures.size(); ++i) {
    if (!ReadMetric(probe.output, spec.monte_carlo->figures[i].y)) {
      Fail("/study/monte_carlo/figures/" + std::to_string(i) + "/y",
               spec.monte_carlo->figures[i].y, expected);
    }
  }
  return probe.output;
}

std::vector<double> InitialValues(const StudySpec& spec) {
  std::vector<double> v;
  for (const auto& variable : spec.variables) v.push_back(variable.initial);
  return v;
}

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

// Scaled violation (metric - bound) / scale within `tolerance`, as the optimizers judge it.
bool Feasible(const Problem& problem, const ProblemEvaluation& e,
              double tolerance = 1e-6) {
  if (!e.ok) return false;
  for (const auto& c : problem.constraints) {
    const double v = e.metrics[c.metric];
    if (!std::isfinite(v)) return false;
    auto scale = [&](double bound) {
      return c.scale ? *c.scale : (bound != 0 ? std::abs(bound) : 1.0);
    };
    if (c.min && (*c.min - v) / scale(*c.min) > tolerance) return false;
    if (c.max && (v - *c.max) / scale(*c.max) > tolerance) return false;
  }
  return true;
}

double ObjectiveValue(const Problem& problem, const ProblemEvaluation& e,
                      size_t i = 0) {
  return e.ok ? e.metrics[problem.objectives[i].metric] : kNaN;
}

// A complete spec `halfcar evaluate` accepts.
nlohmann::json DesignSpecAt(const Context& c, const std::vector<double>& values) {
  nlohmann::json spec = c.evaluator.DesignAt(values);
  spec["name"] = c.spec.name;
  return spec;
}

nlohmann::json ValuesJson(const std::vector<std::string>& paths, const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::object();
  for (size_t i = 0; i < paths.size(); ++i) out[paths[i]] = v[i];
  return out;
}

nlohmann::json MetricsJson(const Context& c, const ProblemEvaluation& e) {
  nlohmann::json out = nlohmann::json::object();
  auto put = [&](const std::string& metric) {
    const double v = e.metrics[MetricIndex(c.problem.metric_names, metric)];
    out[metric] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  for (const auto& o : c.spec.objectives) put(o.metric);
  for (const auto& k : c.spec.constraints) put(k.metric);
  return out;
}

void WriteEvaluationsCsv(Context& c) {
  const auto records = c.evaluator.records();
  CsvTable t;
  t.header.push_back("evaluation");
  for (const auto& p : c.evaluator.fixed_paths()) t.header.push_back(p);
  for (const auto& p : c.evaluator.variable_paths()) t.header.push_back(p);
  for (const auto& m : c.evaluator.metric_names()) t.header.push_back(m);
  for (const char* h : {"status", "reason", "wall_time", "source"}) t.header.push_back(h);
  for (const auto& r : records) {
    std::vector<std::string> row{std::to_string(r.order)};
    for (double v : r.fixed) row.push_back(FormatNumber(v));
    for (double v : r.values) row.push_back(FormatNumber(v));
    for (Eigen::Index i = 0; i < r.evaluation.metrics.size(); ++i) {
      row.push_back(FormatNumber(r.evaluation.metrics[i]));
    }
    row.push_back(r.evaluation.ok ? "ok" : "failed");
    row.push_back(r.evaluation.reason);
    row.push_back(FormatNumber(r.evaluation.wall_time));
    row.push_back(ToString(r.source));
    t.AddRow(std::move(row));
  }
  WriteCsv(c.File("evaluations.csv"), t);
}

// ---- sweep ---------------------------------------------------------------------------------

void WriteFigure(Context& c, const SweepFigure& f,
                 const std::map<std::vector<double>, ProblemEvaluation>& by_point) {
  const auto& vars = c.spec.variables;
  auto index_of = [&](const std::string& path) {
    return static_cast<size_t>(
        std::find_if(vars.begin(), vars.end(), [&](const StudyVariable& v) { return v.path == path; }) -
        vars.begin());
  };
  const size_t xi = index_of(f.x);
  const size_t si = f.series.empty() ? vars.size() : index_of(f.series);
  std::vector<double> series = f.series_values;
  if (series.empty() && si < vars.size()) series = vars[si].values;
  if (series.empty()) series = {kNaN};
  const int y = MetricIndex(c.problem.metric_names, f.y);

  CsvTable t;
  t.header.push_back(f.x);
  for (double s : series) {
    t.header.push_back(si < vars.size() ? f.y + " @ " + f.series + "=" + FormatNumber(s) : f.y);
  }
  // (x, series) -> evaluation. On a grid, variables other than x and series stay at their
  // first value; listed points are taken as they are.
  std::map<std::pair<double, double>, const ProblemEvaluation*> cell;
  for (const auto& [p, e] : by_point) {
    bool others_first = true;
    for (size_t k = 0; k < vars.size() && c.spec.grid; ++k) {
      if (k != xi && k != si && p[k] != vars[k].values.front()) others_first = false;
    }
    if (others_first) cell[{p[xi], si < vars.size() ? p[si] : 0.0}] = &e;
  }
  std::vector<double> xs;
  for (double x : vars[xi].values) {
    if (std::find(xs.begin(), xs.end(), x) == xs.end()) xs.push_back(x);
  }
  if (!c.spec.grid) std::sort(xs.begin(), xs.end());
  for (double x : xs) {
    std::vector<std::string> row{FormatNumber(x)};
    for (double s : series) {
      double value = kNaN;
      const auto it = cell.find({x, si < vars.size() ? s : 0.0});
      if (it != cell.end() && it->second->ok) value = it->second->metrics[y] * f.y_scale;
      row.push_back(FormatNumber(value));
    }
    t.AddRow(std::move(row));
  }
  WriteCsv(c.File(f.name + ".csv"), t);

  PlotSpec plot;
  plot.title = f.title;
  plot.x_label = f.x_label;
  plot.y_label = f.y_label;
  for (size_t k = 0; k < series.size(); ++k) {
    PlotCurve curve;
    curve.data_file = f.name + ".csv";
    curve.x_column = 1;
    curve.y_column = static_cast<int>(k) + 2;
    curve.title = si < vars.size() ? f.series_label + " = " + FormatNumber(series[k]) : f.y_label;
    curve.style = "linespoints pt 7 ps 0.6 lw 2";
    plot.curves.push_back(curve);
  }
  c.Plot(plot, f.name + ".png");
}

void RunSweep(Context& c, nlohmann::json& summary) {
  const auto points = SweepPoints(c.spec);
  const int threads = c.options.threads > 0 ? c.options.threads : c.spec.threads;
  Progress progress("sweep", static_cast<long>(points.size()), c.options.progress);
  std::atomic<long> done{0};
  ParallelFor(static_cast<long>(points.size()), threads, [&](long i) {
    c.evaluator.Evaluate(points[i], i);
    progress.Update(++done, c.evaluator.failed());
  });
  progress.Finish(done, c.evaluator.failed());

  std::map<std::vector<double>, ProblemEvaluation> by_point;
  long best = -1;
  double best_value = kNaN;
  const auto records = c.evaluator.records();
  for (const auto& r : records) {
    by_point[r.values] = r.evaluation;
    if (!c.problem.objectives.empty() && Feasible(c.problem, r.evaluation, c.spec.optimizer.constraint_tolerance)) {
      double v = ObjectiveValue(c.problem, r.evaluation);
      if (c.problem.objectives[0].maximize) v = -v;
      if (best < 0 || v < best_value) best = r.order, best_value = v;
    }
  }
  for (const auto& f : c.spec.figures) WriteFigure(c, f, by_point);
  summary["sweep"] = {{"points", points.size()}, {"mode", c.spec.grid ? "grid" : "points"}};
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : c.spec.figures) {
    figures.push_back({{"name", f.name}, {"title", f.title}, {"csv", f.name + ".csv"},
                       {"png", f.name + ".png"}});
  }
  summary["figures"] = figures;
  if (c.spec.monte_carlo) {
    MonteCarloFiguresResult mc = RunMonteCarloFigures(c.spec, c.store, c.dir.string(),
                                                      c.options.plots, c.options.progress);
    summary["monte_carlo"] = mc.summary;
    for (auto& w : mc.warnings) c.result.warnings.push_back(w);
  }
  if (best >= 0) {
    const auto& r = records[static_cast<size_t>(best)];
    summary["best"] = {{"values", ValuesJson(c.evaluator.variable_paths(), r.values)},
                       {"metrics", MetricsJson(c, r.evaluation)},
                       {"design", DesignSpecAt(c, r.values)}};
    WriteFileAtomically(c.File("best_design.json"), DesignSpecAt(c, r.values).dump(2) + "\n");
  }
}

// ---- optimize ------------------------------------------------------------------------------

ProgressCallback MakeCallback(Progress& progress) {
  return [&progress](int evaluations, double best, bool feasible) {
    progress.Update(evaluations, 0,
                    std::isfinite(best) ? std::optional<double>(best) : std::nullopt, feasible);
  };
}

nlohmann::json OptimizationJson(Context& c, const OptimizationResult& r) {
  nlohmann::json out = {
      {"success", r.success},
      {"termination", r.termination},
      {"message", r.message},
      {"evaluations", r.evaluations},
      {"failed_evaluations", r.failed_evaluations},
      {"wall_time", r.wall_time}};
  if (r.x.size() == static_cast<Eigen::Index>(c.spec.variables.size())) {
    const auto x = ToStd(r.x);
    out["best"] = {{"values", ValuesJson(c.evaluator.variable_paths(), x)},
                   {"metrics", MetricsJson(c, r.best)},
                   {"feasible", Feasible(c.problem, r.best, c.spec.optimizer.constraint_tolerance)},
                   {"design", DesignSpecAt(c, x)}};
  }
  return out;
}

void RunOptimize(Context& c, nlohmann::json& summary) {
  OptimizerOptions options = c.spec.optimizer;
  summary["optimizer"] = {{"library", ToString(options.library)},
                          {"algorithm", options.AlgorithmName()},
                          {"relative_tolerance", options.relative_tolerance},
                          {"max_evaluations", options.max_evaluations},
                          {"starts", options.starts}};
  if (!c.spec.for_each) {
    Progress progress("optimize", options.max_evaluations, c.options.progress);
    const auto r = Optimize(c.problem, options, {}, MakeCallback(progress));
    progress.Finish(r.evaluations, r.failed_evaluations);
    summary["result"] = OptimizationJson(c, r);
    CsvTable t;
    t.header = {"evaluation", "best_objective"};
    for (size_t i = 0; i < r.best_history.size(); ++i) {
      t.AddRow({std::to_string(i + 1), FormatNumber(r.best_history[i])});
    }
    WriteCsv(c.File("convergence.csv"), t);
    c.Plot({"Convergence: " + c.spec.name, "evaluation", "best feasible " + c.spec.objectives[0].metric,
            {{"convergence.csv", 1, 2, "best so far", "lines lw 2"}}, false, false, "top right", ""},
           "convergence.png");
    if (r.x.size() > 0) {
      WriteFileAtomically(c.File("best_design.json"), DesignSpecAt(c, ToStd(r.x)).dump(2) + "\n");
    }
    return;
  }

  // One optimization per for_each value, each started from the previous optimum
  // (continuation: neighbouring speeds have neighbouring optima).
  const ForEach& each = *c.spec.for_each;
  nlohmann::json runs = nlohmann::json::array();
  CsvTable optimum;
  optimum.header.push_back(each.path);
  for (const auto& v : c.spec.variables) optimum.header.push_back(v.path);
  for (const auto& o : c.spec.objectives) optimum.header.push_back(o.metric);
  for (const auto& k : c.spec.constraints) optimum.header.push_back(k.metric);
  optimum.header.push_back("feasible");
  optimum.header.push_back("termination");
  std::vector<std::vector<double>> histories;
  Eigen::VectorXd start;
  for (size_t i = 0; i < each.values.size(); ++i) {
    c.evaluator.SetFixed({each.path}, {each.values[i]});
    Progress progress("optimize " + each.path + " = " + FormatNumber(each.values[i]),
                      options.max_evaluations, c.options.progress);
    const auto r = Optimize(c.problem, options, start, MakeCallback(progress));
    progress.Finish(r.evaluations, r.failed_evaluations);
    nlohmann::json run = OptimizationJson(c, r);
    run["for_each"] = {{"path", each.path}, {"value", each.values[i]}};
    runs.push_back(run);
    histories.push_back(r.best_history);
    std::vector<std::string> row{FormatNumber(each.values[i])};
    const bool have = r.x.size() == static_cast<Eigen::Index>(c.spec.variables.size());
    for (size_t k = 0; k < c.spec.variables.size(); ++k) row.push_back(FormatNumber(have ? r.x[k] : kNaN));
    for (const auto& o : c.spec.objectives) {
      row.push_back(FormatNumber(r.best.ok ? r.best.metrics[MetricIndex(c.problem.metric_names, o.metric)] : kNaN));
    }
    for (const auto& k : c.spec.constraints) {
      row.push_back(FormatNumber(r.best.ok ? r.best.metrics[MetricIndex(c.problem.metric_names, k.metric)] : kNaN));
    }
    row.push_back(Feasible(c.problem, r.best, c.spec.optimizer.constraint_tolerance) ? "true" : "false");
    row.push_back(r.termination);
    optimum.AddRow(std::move(row));
    if (have && Feasible(c.problem, r.best, c.spec.optimizer.constraint_tolerance)) start = ToUnit(c.problem, r.x);
  }
  summary["runs"] = runs;
  WriteCsv(c.File("optimum.csv"), optimum);
  const int columns = static_cast<int>(c.spec.variables.size() + c.spec.objectives.size());
  for (int k = 0; k < columns; ++k) {
    const std::string name = optimum.header[k + 1];
    const std::string png = "optimum_" + Stem(name) + ".png";
    c.Plot({"Optimum " + name + " against " + each.path, each.path, name,
            {{"optimum.csv", 1, k + 2, name, "linespoints pt 7 lw 2"}}, false,
            k < static_cast<int>(c.spec.variables.size()) &&
                c.spec.variables[k].scale == VariableScale::kLog,
            "top left", ""},
           png);
  }
  CsvTable t;
  t.header.push_back("evaluation");
  size_t longest = 0;
  for (size_t i = 0; i < histories.size(); ++i) {
    t.header.push_back(each.path + "=" + FormatNumber(each.values[i]));
    longest = std::max(longest, histories[i].size());
  }
  for (size_t e = 0; e < longest; ++e) {
    std::vector<std::string> row{std::to_string(e + 1)};
    for (const auto& h : histories) row.push_back(FormatNumber(e < h.size() ? h[e] : kNaN));
    t.AddRow(std::move(row));
  }
  WriteCsv(c.File("convergence.csv"), t);
  PlotSpec plot{"Convergence: " + c.spec.name, "evaluation",
                "best feasible " + c.spec.objectives[0].metric, {}, false, false, "top right", ""};
  for (size_t i = 0; i < histories.size(); ++i) {
    plot.curves.push_back({"convergence.csv", 1, static_cast<int>(i) + 2, t.header[i + 1], "lines lw 2"});
  }
  c.Plot(plot, "convergence.png");
}

// ---- pareto --------------------------------------------------------------------------------

void RunPareto(Context& c, nlohmann::json& summary) {
  ParetoOptions options = c.spec.pareto;
  Progress progress("pareto", 0, c.options.progress);
  const auto r = ComputeParetoFront(c.problem, options, MakeCallback(progress));
  progress.Finish(r.evaluations_used, r.failed_evaluations);

  // Front sorted along the first objective.
  std::vector<size_t> order(r.x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return ObjectiveValue(c.problem, r.evaluations[a]) < ObjectiveValue(c.problem, r.evaluations[b]);
  });
  auto row_of = [&](size_t i) {
    std::vector<std::string> row;
    for (Eigen::Index k = 0; k < r.x[i].size(); ++k) row.push_back(FormatNumber(r.x[i][k]));
    for (const auto& o : c.spec.objectives) {
      row.push_back(FormatNumber(r.evaluations[i].metrics[MetricIndex(c.problem.metric_names, o.metric)]));
    }
    for (const auto& k : c.spec.constraints) {
      row.push_back(FormatNumber(r.evaluations[i].metrics[MetricIndex(c.problem.metric_names, k.metric)]));
    }
    return row;
  };
  CsvTable front, knee;
  for (const auto& v : c.spec.variables) front.header.push_back(v.path);
  for (const auto& o : c.spec.objectives) front.header.push_back(o.metric);
  for (const auto& k : c.spec.constraints) front.header.push_back(k.metric);
  knee.header = front.header;
  for (size_t i : order) front.AddRow(row_of(i));
  if (r.knee >= 0) knee.AddRow(row_of(static_cast<size_t>(r.knee)));
  WriteCsv(c.File("pareto.csv"), front);
  WriteCsv(c.File("pareto_knee.csv"), knee);

  nlohmann::json reference = nlohmann::json::object();
  for (size_t i = 0; i < c.spec.objectives.size() && static_cast<Eigen::Index>(i) < r.reference_point.size(); ++i) {
    reference[c.spec.objectives[i].metric] = r.reference_point[static_cast<Eigen::Index>(i)];
  }
  summary["pareto"] = {{"method", ToString(options.method)},
                       {"points_requested", options.points},
                       {"front_size", r.x.size()},
                       {"hypervolume", r.hypervolume},
                       {"reference_point", reference},
                       {"evaluations_used", r.evaluations_used},
                       {"failed_evaluations", r.failed_evaluations},
                       {"wall_time", r.wall_time},
                       {"message", r.message}};
  if (options.method != ParetoMethod::kNsga2) {
    summary["pareto"]["optimizer"] = {{"library", ToString(options.optimizer.library)},
                                      {"algorithm", options.optimizer.AlgorithmName()}};
  }
  if (r.knee >= 0) {
    const auto x = ToStd(r.x[static_cast<size_t>(r.knee)]);
    summary["pareto"]["knee"] = {{"values", ValuesJson(c.evaluator.variable_paths(), x)},
                                 {"metrics", MetricsJson(c, r.evaluations[static_cast<size_t>(r.knee)])},
                                 {"design", DesignSpecAt(c, x)}};
    WriteFileAtomically(c.File("best_design.json"), DesignSpecAt(c, x).dump(2) + "\n");
  }

  // Front in the plane of the first two objectives, over all evaluations.
  const int nv = static_cast<int>(c.spec.variables.size());
  const int nf = static_cast<int>(c.evaluator.fixed_paths().size());
  const int o0 = MetricIndex(c.problem.metric_names, c.spec.objectives[0].metric);
  const int o1 = MetricIndex(c.problem.metric_names, c.spec.objectives[1].metric);
  PlotSpec plot{"Pareto front: " + c.spec.name, c.spec.objectives[0].metric,
                c.spec.objectives[1].metric, {}, false, false, "top right", ""};
  WriteEvaluationsCsv(c);  // the plot reads it
  plot.curves.push_back({"evaluations.csv", 2 + nf + nv + o0, 2 + nf + nv + o1, "all evaluations",
                         "points pt 7 ps 0.3 lc rgb '#b0b0b0'"});
  plot.curves.push_back({"pareto.csv", nv + 1, nv + 2, "non-dominated", "linespoints pt 7 ps 0.8 lw 2 lc rgb '#1f77b4'"});
  plot.curves.push_back({"pareto_knee.csv", nv + 1, nv + 2, "knee", "points pt 9 ps 2.5 lc rgb '#d62728'"});
  c.Plot(plot, "pareto.png");
}

}  // namespace

RunResult RunStudy(const StudySpec& spec, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = options.out_dir.empty() ? fs::path("results") / spec.name : fs::path(options.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("--out: " + dir.string() + " cannot be created as a directory (" + ec.message() + ")");
  }
  EvaluationStore store((dir / "evaluations.sqlite").string());
  const long stored_before = store.Count();

  std::vector<std::string> paths;
  for (const auto& v : spec.variables) paths.push_back(v.path);
  DesignEvaluator evaluator(spec.design, spec.base_dir, paths, &store);
  if (spec.for_each) evaluator.SetFixed({spec.for_each->path}, {spec.for_each->values.front()});
  const std::vector<double> first =
      spec.kind == StudyKind::kSweep ? SweepPoints(spec).front() : InitialValues(spec);
  const nlohmann::json probe = CheckMetrics(spec, evaluator, first);

  std::vector<std::string> metrics = NumericLeaves(probe, {"/spec", "/version"});
  std::vector<std::string> required;
  for (const auto& o : spec.objectives) required.push_back(o.metric);
  for (const auto& k : spec.constraints) required.push_back(k.metric);
  for (const auto& m : required) {
    if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
  }
  evaluator.SetMetrics(metrics, required);

  Context c{spec, options, dir, evaluator, store, {}, {}};
  c.problem.variables = ToOptimizationVariables(spec);
  c.problem.metric_names = metrics;
  for (const auto& o : spec.objectives) c.problem.objectives.push_back({MetricIndex(metrics, o.metric), o.maximize});
  for (const auto& k : spec.constraints) c.problem.constraints.push_back({MetricIndex(metrics, k.metric), k.min, k.max, k.scale});
  c.problem.evaluate = [&evaluator](const Eigen::VectorXd& x) { return evaluator.Evaluate(ToStd(x)); };

  nlohmann::json summary = {{"name", spec.name}, {"kind", ToString(spec.kind)}};
  switch (spec.kind) {
    case StudyKind::kSweep: RunSweep(c, summary); break;
    case StudyKind::kOptimize: RunOptimize(c, summary); break;
    case StudyKind::kPareto: RunPareto(c, summary); break;
  }
  WriteEvaluationsCsv(c);

  RunResult& result = c.result;
  result.evaluations = static_cast<long>(evaluator.records().size());
  result.computed = evaluator.computed();
  result.from_store = evaluator.from_store();
  result.repeated = evaluator.repeated();
  result.failed = evaluator.failed();
  summary["evaluations"] = {{"requested", result.evaluations},
                            {"computed", result.computed},
                            {"from_store", result.from_store},
                            {"repeated", result.repeated},
                            {"failed", result.failed},
                            {"store", {{"file", "evaluations.sqlite"},
                                       {"records_before", stored_before},
                                       {"records_after", store.Count()}}}};
  summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["warnings"] = result.warnings;
  summary["study"] = spec.document;
  summary["version"] = kVersion;
  WriteFileAtomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  result.summary = summary;
  return result;
}

}  // namespace halfcar
