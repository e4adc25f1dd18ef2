#include "study/study_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/parallel_for.h"
#include "report/simulation_report.h"
#include "spec/design_pointer.h"
#include "spec/json_pointer.h"

namespace halfcar {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

// A label's quantity: "front damping [N s/m]" without " [N s/m]".
std::string WithoutUnit(const std::string& label) {
  const size_t open = label.rfind(" [");
  return open != std::string::npos && label.back() == ']' ? label.substr(0, open) : label;
}

// A legend entry for a value under a study's own series label: "V [m/s]" and 5 read
// "V = 5 m/s", the unit after the value; a label without a unit, "label = value".
std::string LabelledValue(const std::string& label, const std::string& value) {
  const size_t open = label.rfind(" [");
  if (open != std::string::npos && label.back() == ']') {
    const std::string unit = label.substr(open + 2, label.size() - open - 3);
    return label.substr(0, open) + " = " + value + (unit == "-" ? "" : " " + unit);
  }
  return label + " = " + value;
}

// The value at `rms_pointer` (/rms/...) of the same path below `tree` of a Monte Carlo result.
double At(const nlohmann::json& result, const std::string& tree, const std::string& rms_pointer) {
  const auto v = ReadMetric(result, "/" + tree + rms_pointer.substr(4));
  return v ? *v : kNaN;
}

}  // namespace

StudyWriter::StudyWriter(const StudySpec& spec, const StudyProblem& problem,
                         const DesignEvaluator& evaluator, fs::path dir, bool plots,
                         FigureFormat format)
    : spec_(spec), problem_(problem), evaluator_(evaluator), dir_(std::move(dir)), plots_(plots),
      format_(format) {}

void StudyWriter::Plot(const PlotSpec& plot, const std::string& stem) {
  if (plots_) queued_plots_.push_back({plot, File(FigureFile(stem))});
}

void StudyWriter::DrawPlots(int threads) {
  // Each figure is its own gnuplot process reading the CSV files already written, into
  // files of its own name: they can be drawn side by side, outcomes taken in queue order.
  std::vector<PlotOutcome> outcomes(queued_plots_.size());
  ParallelFor(static_cast<long>(queued_plots_.size()), threads, [&](long i) {
    const QueuedPlot& q = queued_plots_[static_cast<size_t>(i)];
    outcomes[static_cast<size_t>(i)] = WritePlot(q.plot, q.file, format_);
  });
  for (const PlotOutcome& outcome : outcomes) {
    if (!outcome.written) warnings_.push_back(outcome.message);
  }
  queued_plots_.clear();
}

bool StudyWriter::RoadPsdWanted() const {
  // Always redrawn (one realization): a file left by an earlier run may be of another design
  // or program version.
  return spec_.monte_carlo && !spec_.monte_carlo->psd_figure.empty();
}

nlohmann::json StudyWriter::DesignSpecAt(const std::vector<double>& values,
                                         const std::vector<double>* fixed) const {
  nlohmann::json spec = fixed ? evaluator_.DesignAt(values, *fixed) : evaluator_.DesignAt(values);
  spec["name"] = spec_.name;
  return spec;
}

nlohmann::json StudyWriter::ValuesJson(const std::vector<double>& values) const {
  nlohmann::json out = nlohmann::json::object();
  const auto& paths = evaluator_.variable_paths();
  for (size_t i = 0; i < paths.size(); ++i) out[paths[i]] = DesignValueJson(paths[i], values[i]);
  return out;
}

nlohmann::json StudyWriter::FeasibilityJson(const ProblemEvaluation& e) const {
  const double violation = ConstraintViolation(problem_.problem, e);
  nlohmann::json out = {
      {"feasible", IsFeasible(problem_.problem, e, spec_.optimizer.constraint_tolerance)},
      {"constraint_violation", std::isfinite(violation) ? nlohmann::json(violation) : nlohmann::json()}};
  const std::string text = ViolationText(e);
  if (!text.empty()) out["violated"] = text;
  return out;
}

std::string StudyWriter::ViolationText(const ProblemEvaluation& e) const {
  if (!e.ok) return "";
  std::string out;
  const double tolerance = spec_.optimizer.constraint_tolerance;
  for (const StudyConstraint& c : spec_.constraints) {
    const double v = e.metrics[problem_.MetricIndex(c.metric)];
    const std::string unit = MetricUnit(c.metric);
    const std::string with_unit = unit.empty() || unit == "-" ? "" : " " + unit;
    // Four digits: a line to read (summary.json's metrics hold the exact values).
    const auto digits = [](double x) {
      char text[32];
      std::snprintf(text, sizeof text, "%.4g", x);
      return std::string(text);
    };
    const auto add = [&](double bound, const char* side, double scaled) {
      if (!(scaled > tolerance)) return;
      out += (out.empty() ? "" : "; ") + c.metric + " = " + digits(v) + with_unit + " " + side +
             " " + digits(bound) + with_unit + " (scaled violation " + digits(scaled) + ")";
    };
    const auto scale = [&](double bound) { return c.scale ? *c.scale : bound != 0 ? std::abs(bound) : 1.0; };
    if (c.max) add(*c.max, "above its max", (v - *c.max) / scale(*c.max));
    if (c.min) add(*c.min, "below its min", (*c.min - v) / scale(*c.min));
  }
  return out;
}

void StudyWriter::WriteBestDesign(const std::vector<double>& values, const ProblemEvaluation& e,
                                  const std::vector<double>* fixed) const {
  nlohmann::json spec = DesignSpecAt(values, fixed);
  if (!spec_.constraints.empty()) {
    const nlohmann::json f = FeasibilityJson(e);
    spec["feasible"] = f["feasible"];
    spec["constraint_violation"] = f["constraint_violation"];
  }
  WriteFileAtomically(File("best_design.json"), spec.dump(2) + "\n");
  // Each scenario's complete design: what `halfcar evaluate` of that case takes.
  for (int k = 0; k < evaluator_.designs().scenario_count(); ++k) {
    const std::string& name = evaluator_.designs().scenario(k).name;
    nlohmann::json one = evaluator_.ScenarioDesignAt(values, k);
    one["name"] = spec_.name + " (" + name + ")";
    WriteFileAtomically(File("best_design." + name + ".json"), one.dump(2) + "\n");
  }
}

nlohmann::json StudyWriter::MetricsJson(const ProblemEvaluation& e) const {
  nlohmann::json out = nlohmann::json::object();
  auto put = [&](const std::string& metric) {
    const double v = e.metrics[problem_.MetricIndex(metric)];
    out[metric] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  for (const auto& o : spec_.objectives) put(o.metric);
  for (const auto& k : spec_.constraints) put(k.metric);
  // With scenarios each scenario's value of every output they name, side by side.
  for (const StudyScenario& scenario : spec_.scenarios) {
    for (const auto& o : spec_.objectives) put(ScenarioMetric(scenario.name, std::string(ScenarioOutput(o.metric))));
    for (const auto& k : spec_.constraints) put(ScenarioMetric(scenario.name, std::string(ScenarioOutput(k.metric))));
  }
  return out;
}

void StudyWriter::AddEvaluations(const std::vector<EvaluationRecord>& records) {
  if (evaluations_written_) throw std::logic_error("StudyWriter: rows after evaluations.csv was written");
  const bool constrained = !spec_.constraints.empty();
  if (!evaluations_) {
    std::vector<std::string>& header = evaluations_header_;
    header = {"evaluation"};
    for (const auto& p : evaluator_.fixed_paths()) header.push_back(p);
    for (const auto& p : evaluator_.variable_paths()) header.push_back(p);
    for (const auto& m : evaluator_.metric_names()) header.push_back(m);
    if (constrained) header.push_back("feasible");
    for (const char* h : {"status", "reason", "wall_time", "source"}) header.push_back(h);
    evaluations_.emplace(File("evaluations.csv"), header);
  }
  const auto& fixed_paths = evaluator_.fixed_paths();
  const auto& variable_paths = evaluator_.variable_paths();
  const int o0 = spec_.kind == StudyKind::kPareto ? problem_.MetricIndex(spec_.objectives[0].metric) : -1;
  const int o1 = spec_.kind == StudyKind::kPareto ? problem_.MetricIndex(spec_.objectives[1].metric) : -1;
  // Row by row: a long study's table as text (or as a table of fields) would be the largest
  // thing in memory, far larger than the records it comes from.
  std::vector<std::string> row;
  for (const auto& r : records) {
    row.assign({std::to_string(r.order)});
    for (size_t k = 0; k < r.fixed.size(); ++k) row.push_back(DesignValueText(fixed_paths[k], r.fixed[k]));
    for (size_t k = 0; k < r.values.size(); ++k) row.push_back(DesignValueText(variable_paths[k], r.values[k]));
    for (Eigen::Index i = 0; i < r.evaluation.metrics.size(); ++i) {
      const double v = r.evaluation.metrics[i];
      const OutputDeclaration* d = problem_.declarations[static_cast<size_t>(i)];
      if (d && d->kind == OutputKind::kLabel) {
        row.push_back(std::isfinite(v) ? std::string(d->labels[static_cast<size_t>(v)]) : "");
      } else {
        row.push_back(FormatNumber(v));
      }
    }
    const bool feasible = IsFeasible(problem_.problem, r.evaluation, spec_.optimizer.constraint_tolerance);
    if (constrained) row.push_back(feasible ? "true" : "false");
    if (feasible) {
      any_feasible_ = true;
      if (o0 >= 0 && std::isfinite(r.evaluation.metrics[o0]) && std::isfinite(r.evaluation.metrics[o1])) {
        const double xy[2] = {r.evaluation.metrics[o0], r.evaluation.metrics[o1]};
        for (int k = 0; k < 2; ++k) {
          range_[k][0] = have_range_ ? std::min(range_[k][0], xy[k]) : xy[k];
          range_[k][1] = have_range_ ? std::max(range_[k][1], xy[k]) : xy[k];
        }
        have_range_ = true;
      }
    }
    const double violation = ConstraintViolation(problem_.problem, r.evaluation);
    if (constrained && std::isfinite(violation) &&
        (!least_violation_ || violation < least_violation_value_)) {
      least_violation_ = r;
      least_violation_value_ = violation;
    }
    row.push_back(r.evaluation.ok ? "ok" : "failed");
    row.push_back(r.evaluation.reason);
    row.push_back(FormatNumber(r.evaluation.wall_time));
    row.push_back(ToString(r.source));
    evaluations_->WriteRow(row);
  }
}

void StudyWriter::WriteEvaluations() {
  if (evaluations_written_) throw std::logic_error("StudyWriter: evaluations.csv written twice");
  AddEvaluations({});  // the header alone if there were no rows
  evaluations_->Commit();
  evaluations_.reset();
  evaluations_written_ = true;
  // Each column's unit, in the table's order: the design fields', the outputs' (the output
  // table's), "s" for the wall time, "" for text and counts of rows.
  CsvTable units;
  units.header = {"column", "unit"};
  const size_t fixed = evaluator_.fixed_paths().size(), variables = evaluator_.variable_paths().size();
  for (size_t c = 0; c < evaluations_header_.size(); ++c) {
    const std::string& name = evaluations_header_[c];
    std::string unit;
    if (c >= 1 && c < 1 + fixed + variables) {
      unit = VariableUnit(name);
    } else if (name == "wall_time") {
      unit = "s";
    } else if (c >= 1 + fixed + variables && name.front() == '/') {
      unit = MetricUnit(name);
    }
    units.AddRow({name, unit});
  }
  WriteCsv(File("evaluations_units.csv"), units);
}

// ---- sweep ---------------------------------------------------------------------------------

StudyWriter::SweepFigureCells StudyWriter::CellsOf(const SweepFigure& f) const {
  const auto& vars = spec_.variables;
  auto index_of = [&](const std::string& path) {
    return static_cast<size_t>(
        std::find_if(vars.begin(), vars.end(), [&](const StudyVariable& v) { return v.path == path; }) -
        vars.begin());
  };
  SweepFigureCells cells;
  cells.x = index_of(f.x);
  cells.series = f.series.empty() ? vars.size() : index_of(f.series);
  cells.series_values = f.series_values;
  if (cells.series_values.empty() && cells.series < vars.size()) {
    cells.series_values = vars[cells.series].values;
  }
  if (cells.series_values.empty()) cells.series_values = {kNaN};
  cells.metric = problem_.MetricIndex(f.y);
  return cells;
}

void StudyWriter::AddSweepRows(const std::vector<EvaluationRecord>& records) {
  if (sweep_cells_.empty()) {
    for (const auto& f : spec_.figures) sweep_cells_.push_back(CellsOf(f));
  }
  const auto& vars = spec_.variables;
  for (size_t k = 0; k < spec_.figures.size(); ++k) {
    SweepFigureCells& c = sweep_cells_[k];
    const bool series = c.series < vars.size();
    // On a grid, variables other than x and series stay at their first value; listed points
    // are taken as they are (a later row of the same cell replaces an earlier one).
    for (const EvaluationRecord& r : records) {
      const std::vector<double>& p = r.values;
      bool others_first = true;
      for (size_t i = 0; i < vars.size() && spec_.grid; ++i) {
        if (i != c.x && i != c.series && p[i] != vars[i].values.front()) others_first = false;
      }
      if (!others_first) continue;
      c.value[{p[c.x], series ? p[c.series] : 0.0}] =
          r.evaluation.ok ? r.evaluation.metrics[c.metric] * spec_.figures[k].y_scale : kNaN;
    }
  }
}

void StudyWriter::WriteSweepFigure(const SweepFigure& f, const SweepFigureCells& c) {
  const auto& vars = spec_.variables;
  const bool has_series = c.series < vars.size();
  const std::vector<double>& series = c.series_values;

  CsvTable t;
  t.header.push_back(f.x);
  for (double s : series) {
    t.header.push_back(has_series ? f.y + " @ " + f.series + "=" + DesignValueText(f.series, s) : f.y);
  }
  // Each x once, in the listed order (a set: a listed sweep may have 10^6 points).
  std::vector<double> xs;
  std::set<double> seen;
  for (double x : vars[c.x].values) {
    if (seen.insert(x).second) xs.push_back(x);
  }
  if (!spec_.grid) std::sort(xs.begin(), xs.end());
  for (double x : xs) {
    std::vector<std::string> row{FormatNumber(x)};
    for (double s : series) {
      const auto it = c.value.find({x, has_series ? s : 0.0});
      row.push_back(FormatNumber(it != c.value.end() ? it->second : kNaN));
    }
    t.AddRow(std::move(row));
  }
  WriteCsv(File(f.name + ".csv"), t);

  PlotSpec plot;
  plot.title = f.title;
  // Labels the study left at their defaults (the pointers) name the quantity and its unit.
  plot.x_label = f.x_label == f.x ? VariableLabel(f.x) : f.x_label;
  plot.y_label = f.y_label == f.y ? MetricLabel(f.y, f.y_scale) : f.y_label;
  for (size_t k = 0; k < series.size(); ++k) {
    PlotCurve curve;
    curve.data_file = f.name + ".csv";
    curve.x_column = 1;
    curve.y_column = static_cast<int>(k) + 2;
    // A legend in words ("preview distance = 2 m") unless the study named the series.
    curve.title = !has_series            ? plot.y_label
                  : f.series_label == f.series ? VariableValueLabel(f.series, series[k])
                                         : LabelledValue(f.series_label, DesignValueText(f.series, series[k]));
    curve.style = "linespoints pt 7 ps 0.6 lw 2";
    plot.curves.push_back(curve);
  }
  Plot(plot, f.name);
}

nlohmann::json StudyWriter::WriteMonteCarloFigures(const MonteCarloPoints& mc_points) {
  const MonteCarloFigures& mc = *spec_.monte_carlo;
  const size_t nx = mc.x_values.size();
  auto result = [&](size_t s, size_t i) -> const nlohmann::json& {
    return mc_points.points[s * nx + i].result;
  };
  const auto series_text = [&](double v) {
    return mc.series_choices.empty() ? FormatNumber(v) : mc.series_choices[static_cast<size_t>(v)];
  };
  for (const auto& f : mc.figures) {
    CsvTable t;
    t.header.push_back(mc.x);
    for (double sv : mc.series_values) {
      const std::string tag = " @ " + mc.series + "=" + series_text(sv);
      for (const char* what : {"equivalent_linear", "band_limited_linear", "monte_carlo", "monte_carlo_stderr"}) {
        t.header.push_back(f.y + " " + what + tag);
      }
    }
    for (size_t i = 0; i < nx; ++i) {
      std::vector<std::string> row{FormatNumber(mc.x_values[i])};
      for (size_t s = 0; s < mc.series_values.size(); ++s) {
        for (const char* tree : {"equivalent_linear", "band_limited_linear", "rms", "rms_stderr"}) {
          row.push_back(FormatNumber(At(result(s, i), tree, f.y) * f.y_scale));
        }
      }
      t.AddRow(std::move(row));
    }
    WriteCsv(File(f.name + ".csv"), t);
    if (!plots_) continue;
    CsvTable two_se = t;  // error bars of +-2 standard errors (~95 %)
    for (auto& row : two_se.rows) {
      for (size_t k = 4; k < row.size(); k += 4) row[k] = FormatNumber(2 * std::stod(row[k]));
    }
    WriteCsv(File(f.name + "_2se.csv"), two_se);
    PlotSpec plot;
    plot.title = f.title;
    plot.x_label = f.x_label == mc.x ? VariableLabel(mc.x) : f.x_label;
    plot.y_label = f.y_label == f.y ? MetricLabel(f.y, f.y_scale) : f.y_label;
    const char* dashes[] = {"dt 1", "dt 2", "dt 3", "dt 4"};
    for (size_t s = 0; s < mc.series_values.size(); ++s) {
      const int base = 2 + 4 * static_cast<int>(s);
      const std::string label = f.series_label == mc.series
                                    ? VariableValueLabel(mc.series, mc.series_values[s])
                                    : LabelledValue(f.series_label, series_text(mc.series_values[s]));
      // One colour of the palette per series value, so that the three curves of one value
      // read as one.
      const std::string color = "lc rgb " + GnuplotQuote(std::string(PlotColour(static_cast<int>(s))));
      const std::string band = FormatNumber(spec_.monte_carlo_options.road.cutoff_frequency);
      plot.curves.push_back({f.name + ".csv", 1, base, "equivalent linearization, " + label,
                             std::string("lines lw 2 ") + dashes[s % 4] + " " + color});
      plot.curves.push_back({f.name + ".csv", 1, base + 1, "band-limited linear (" + band + " Hz), " + label,
                             "lines lw 1 dt 3 " + color});
      // Simulated rms with +- 2 standard errors.
      PlotCurve sim{f.name + "_2se.csv", 1, base + 2, "Monte Carlo (+-2 s.e.), " + label,
                    std::string("yerrorbars pt ") + (s == 0 ? "7" : "3") + " ps 1.3 " + color,
                    base + 3};
      plot.curves.push_back(sim);
    }
    Plot(plot, f.name);
  }
  if (mc_points.first && !mc.psd_figure.empty()) {
    WriteRoadPsdCsv(File(mc.psd_figure + ".csv"), mc_points.first_design,
                    spec_.monte_carlo_options, *mc_points.first);
  }
  if (!mc.psd_figure.empty() && fs::exists(dir_ / (mc.psd_figure + ".csv"))) {
    const std::string csv = mc.psd_figure + ".csv";
    PlotSpec plot;
    plot.title = "Fig. 9: simulated and target PSD of the road profile (front wheel)";
    plot.x_label = "frequency [Hz]";
    plot.y_label = "road displacement PSD [m²/(rad/s)], one-sided";
    plot.curves = {{csv, 1, 3, "simulated (Welch)", "lines lw 1 lc rgb " + GnuplotQuote(PlotColour(0))},
                   {csv, 1, 4, "target 2 c V / ω²", "lines lw 2 dt 2 lc rgb " + GnuplotQuote(PlotColour(1))}};
    plot.log_x = plot.log_y = true;
    plot.settings = "set xrange [0.1:100]";
    Plot(plot, mc.psd_figure);
  }
  nlohmann::json points = nlohmann::json::array();
  for (const MonteCarloPoint& p : mc_points.points) {
    const nlohmann::json series =
        mc.series_choices.empty() ? nlohmann::json(p.series) : nlohmann::json(series_text(p.series));
    points.push_back({{mc.x, p.x}, {mc.series, series}, {"result", p.result}});
  }
  return {{"settings", spec_.monte_carlo_block},
          {"simulations", mc_points.points.size()},
          {"computed", mc_points.computed},
          {"from_store", mc_points.from_store},
          {"points", points}};
}

nlohmann::json StudyWriter::WriteSweep(const SweepStudyResult& r) {
  if (sweep_cells_.empty()) AddSweepRows({});
  for (size_t k = 0; k < spec_.figures.size(); ++k) {
    WriteSweepFigure(spec_.figures[k], sweep_cells_[k]);
  }
  nlohmann::json summary;
  summary["sweep"] = {{"points", r.points}, {"mode", spec_.grid ? "grid" : "points"}};
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : spec_.figures) {
    figures.push_back({{"name", f.name}, {"title", f.title}, {"csv", f.name + ".csv"},
                       {FileExtension(format_), FigureFile(f.name)}});
  }
  summary["figures"] = figures;
  if (r.monte_carlo) summary["monte_carlo"] = WriteMonteCarloFigures(*r.monte_carlo);
  if (r.best) {
    const EvaluationRecord& best = *r.best;
    summary["best"] = {{"values", ValuesJson(best.values)},
                       {"metrics", MetricsJson(best.evaluation)},
                       {"design", DesignSpecAt(best.values)}};
    if (!spec_.constraints.empty()) summary["best"].update(FeasibilityJson(best.evaluation));
    WriteBestDesign(best.values, best.evaluation);
    wrote_best_ = true;
  }
  return summary;
}

// ---- optimize ------------------------------------------------------------------------------

nlohmann::json StudyWriter::OptimizationJson(const OptimizationResult& r,
                                             const std::vector<double>* fixed) const {
  nlohmann::json out = {
      {"success", r.success},
      {"termination", r.termination},
      {"message", r.message},
      {"evaluations", r.evaluations},
      {"failed_evaluations", r.failed_evaluations},
      {"wall_time", r.wall_time}};
  if (r.x.size() == static_cast<Eigen::Index>(problem_.problem.variables.size())) {
    const auto x = ToStd(r.x);
    out["best"] = {{"values", ValuesJson(x)}, {"metrics", MetricsJson(r.best)}};
    out["best"].update(FeasibilityJson(r.best));
    out["best"]["design"] = DesignSpecAt(x, fixed);
  }
  return out;
}

nlohmann::json StudyWriter::WriteOptimize(const OptimizeStudyResult& result) {
  const OptimizerOptions& options = spec_.optimizer;
  nlohmann::json summary;
  summary["optimizer"] = {{"library", options.library},
                          {"algorithm", options.AlgorithmName()},
                          {"gradient", !options.UsesGradient() ? "none"
                                       : UsesExactGradient(spec_) ? "exact"
                                                                  : "finite_difference"},
                          {"relative_tolerance", options.relative_tolerance},
                          {"max_evaluations", options.max_evaluations},
                          {"starts", options.starts}};
  const std::string& objective = spec_.objectives[0].metric;
  if (!spec_.for_each) {
    const OptimizationResult& r = result.runs.front();
    summary["result"] = OptimizationJson(r);
    CsvTable t;
    t.header = {"evaluation", "best_objective"};
    for (size_t i = 0; i < r.best_history.size(); ++i) {
      t.AddRow({std::to_string(i + 1), FormatNumber(r.best_history[i])});
    }
    WriteCsv(File("convergence.csv"), t);
    if (!IsFeasible(problem_.problem, r.best, spec_.optimizer.constraint_tolerance)) {
      infeasible_runs_.push_back({"", r.best.ok ? ViolationText(r.best) : r.message});
    }
    if (std::none_of(r.best_history.begin(), r.best_history.end(), [](double v) { return std::isfinite(v); })) {
      // Nothing to draw: no evaluation met the constraints, so there is no best feasible value.
      if (plots_) {
        warnings_.push_back("convergence." + std::string(FileExtension(format_)) +
                            ": not drawn: no evaluation met the constraints, so there is no best "
                            "feasible objective to plot (convergence.csv holds NaN)");
      }
    } else {
      PlotSpec plot;
      plot.title = "Convergence: " + spec_.name;
      plot.x_label = "evaluation";
      plot.y_label = "best feasible " + MetricLabel(objective);
      plot.curves = {{"convergence.csv", 1, 2, "best feasible design so far", "lines lw 2"}};
      Plot(plot, "convergence");
    }
    if (r.x.size() > 0) {
      WriteBestDesign(ToStd(r.x), r.best);
      wrote_best_ = true;
    }
    return summary;
  }

  const ForEach& each = *spec_.for_each;
  nlohmann::json runs = nlohmann::json::array();
  CsvTable optimum;
  optimum.header.push_back(each.path);
  for (const auto& v : spec_.variables) optimum.header.push_back(v.path);
  for (const auto& o : spec_.objectives) optimum.header.push_back(o.metric);
  for (const auto& k : spec_.constraints) optimum.header.push_back(k.metric);
  optimum.header.push_back("feasible");
  optimum.header.push_back("termination");
  for (size_t i = 0; i < result.runs.size(); ++i) {
    const OptimizationResult& r = result.runs[i];
    const std::vector<double> fixed{result.for_each_values[i]};
    nlohmann::json run = OptimizationJson(r, &fixed);
    run["for_each"] = {{"path", each.path}, {"value", result.for_each_values[i]}};
    runs.push_back(run);
    std::vector<std::string> row{FormatNumber(result.for_each_values[i])};
    const bool have = r.x.size() == static_cast<Eigen::Index>(spec_.variables.size());
    for (size_t k = 0; k < spec_.variables.size(); ++k) {
      row.push_back(FormatNumber(have ? r.x[static_cast<Eigen::Index>(k)] : kNaN));
    }
    for (const auto& o : spec_.objectives) row.push_back(FormatNumber(problem_.Metric(r.best, o.metric)));
    for (const auto& k : spec_.constraints) row.push_back(FormatNumber(problem_.Metric(r.best, k.metric)));
    const bool feasible = IsFeasible(problem_.problem, r.best, spec_.optimizer.constraint_tolerance);
    row.push_back(feasible ? "true" : "false");
    row.push_back(r.termination);
    optimum.AddRow(std::move(row));
    if (!feasible) {
      infeasible_runs_.push_back({each.path + " = " + FormatNumber(result.for_each_values[i]),
                                  r.best.ok ? ViolationText(r.best) : r.message});
    }
  }
  summary["runs"] = runs;
  WriteCsv(File("optimum.csv"), optimum);
  const int columns = static_cast<int>(spec_.variables.size() + spec_.objectives.size());
  for (int k = 0; k < columns; ++k) {
    const std::string name = optimum.header[static_cast<size_t>(k) + 1];
    const bool log_y = k < static_cast<int>(spec_.variables.size()) &&
                       spec_.variables[static_cast<size_t>(k)].scale == VariableScale::kLog;
    const std::string label =
        k < static_cast<int>(spec_.variables.size()) ? VariableLabel(name) : MetricLabel(name);
    PlotSpec plot;
    const std::string against = WithoutUnit(VariableLabel(each.path));
    plot.title = "Optimum " + WithoutUnit(label) + " against " + against;
    plot.x_label = VariableLabel(each.path);
    plot.y_label = label;
    plot.curves = {{"optimum.csv", 1, k + 2, "optimum for each " + against, "linespoints pt 7 lw 2"}};
    plot.log_y = log_y;
    Plot(plot, "optimum_" + Stem(name));
  }
  CsvTable t;
  t.header.push_back("evaluation");
  size_t longest = 0;
  for (size_t i = 0; i < result.runs.size(); ++i) {
    t.header.push_back(each.path + "=" + FormatNumber(result.for_each_values[i]));
    longest = std::max(longest, result.runs[i].best_history.size());
  }
  for (size_t e = 0; e < longest; ++e) {
    std::vector<std::string> row{std::to_string(e + 1)};
    for (const auto& r : result.runs) {
      row.push_back(FormatNumber(e < r.best_history.size() ? r.best_history[e] : kNaN));
    }
    t.AddRow(std::move(row));
  }
  WriteCsv(File("convergence.csv"), t);
  PlotSpec plot;
  plot.title = "Convergence: " + spec_.name;
  plot.x_label = "evaluation";
  plot.y_label = "best feasible " + MetricLabel(objective);
  for (size_t i = 0; i < result.runs.size(); ++i) {
    const auto& history = result.runs[i].best_history;
    // A run that never met the constraints has nothing to draw (its column is NaN).
    if (std::none_of(history.begin(), history.end(), [](double v) { return std::isfinite(v); })) continue;
    plot.curves.push_back({"convergence.csv", 1, static_cast<int>(i) + 2,
                           VariableValueLabel(each.path, result.for_each_values[i]), "lines lw 2"});
  }
  if (!plot.curves.empty()) {
    Plot(plot, "convergence");
  } else if (plots_) {
    warnings_.push_back("convergence." + std::string(FileExtension(format_)) +
                        ": not drawn: no run met the constraints, so there is no best feasible "
                        "objective to plot (convergence.csv holds NaN)");
  }
  return summary;
}

// ---- pareto --------------------------------------------------------------------------------

nlohmann::json StudyWriter::WritePareto(const ParetoResult& r) {
  const ParetoOptions& options = spec_.pareto;
  // Front sorted along the first objective.
  const std::string& first = spec_.objectives[0].metric;
  std::vector<size_t> order(r.x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return problem_.Metric(r.evaluations[a], first) < problem_.Metric(r.evaluations[b], first);
  });
  auto row_of = [&](size_t i) {
    std::vector<std::string> row;
    for (Eigen::Index k = 0; k < r.x[i].size(); ++k) row.push_back(FormatNumber(r.x[i][k]));
    for (const auto& o : spec_.objectives) row.push_back(FormatNumber(problem_.Metric(r.evaluations[i], o.metric)));
    for (const auto& k : spec_.constraints) row.push_back(FormatNumber(problem_.Metric(r.evaluations[i], k.metric)));
    return row;
  };
  CsvTable front, knee;
  for (const auto& column : evaluator_.variable_paths()) front.header.push_back(column);
  for (const auto& o : spec_.objectives) front.header.push_back(o.metric);
  for (const auto& k : spec_.constraints) front.header.push_back(k.metric);
  knee.header = front.header;
  for (size_t i : order) front.AddRow(row_of(i));
  if (r.knee >= 0) knee.AddRow(row_of(static_cast<size_t>(r.knee)));
  WriteCsv(File("pareto.csv"), front);
  WriteCsv(File("pareto_knee.csv"), knee);

  nlohmann::json reference = nlohmann::json::object();
  for (size_t i = 0; i < spec_.objectives.size() && static_cast<Eigen::Index>(i) < r.reference_point.size(); ++i) {
    reference[spec_.objectives[i].metric] = r.reference_point[static_cast<Eigen::Index>(i)];
  }
  nlohmann::json pareto = {{"method", ToString(options.method)},
                           {"points_requested", options.points},
                           {"front_size", r.x.size()},
                           {"hypervolume", r.hypervolume},
                           {"reference_point", reference},
                           {"evaluations_used", r.evaluations_used},
                           {"failed_evaluations", r.failed_evaluations},
                           {"wall_time", r.wall_time},
                           {"message", r.message}};
  if (options.method != ParetoMethod::kNsga2) {
    pareto["optimizer"] = {{"library", options.optimizer.library},
                           {"algorithm", options.optimizer.AlgorithmName()},
                           {"gradient", !options.optimizer.UsesGradient() ? "none"
                                        : UsesExactGradient(spec_)       ? "exact"
                                                                         : "finite_difference"}};
  }
  if (r.knee >= 0) {
    const auto x = ToStd(r.x[static_cast<size_t>(r.knee)]);
    const ProblemEvaluation& knee_evaluation = r.evaluations[static_cast<size_t>(r.knee)];
    pareto["knee"] = {{"values", ValuesJson(x)},
                      {"metrics", MetricsJson(knee_evaluation)},
                      {"design", DesignSpecAt(x)}};
    WriteBestDesign(x, knee_evaluation);
    wrote_best_ = true;
  }
  // The figure waits for every row (Finish): its axes span the feasible evaluations.
  pareto_plot_.emplace();
  return {{"pareto", pareto}};
}

void StudyWriter::QueueParetoPlot() {
  // The front in the plane of the first two objectives; a third objective colours the points
  // (palette with its own axis), so that every objective is seen. Behind it the evaluations:
  // the feasible ones grey, the infeasible ones faint, and (unless the study's pareto block
  // asks for "plot_range": "all") the axes span the feasible ones, so that designs far off
  // the constraints do not squash the front into a corner.
  const int nv = static_cast<int>(problem_.problem.variables.size());
  const int nf = static_cast<int>(evaluator_.fixed_paths().size());
  const int o0 = problem_.MetricIndex(spec_.objectives[0].metric);
  const int o1 = problem_.MetricIndex(spec_.objectives[1].metric);
  PlotSpec plot;
  plot.title = "Pareto front: " + spec_.name;
  plot.x_label = MetricLabel(spec_.objectives[0].metric);
  plot.y_label = MetricLabel(spec_.objectives[1].metric);
  const int x = 2 + nf + nv + o0, y = 2 + nf + nv + o1;
  // The plot reads evaluations.csv, which is whole before DrawPlots (study_runner.cc).
  if (spec_.constraints.empty()) {
    plot.curves.push_back({"evaluations.csv", x, y, "evaluations", "points pt 7 ps 0.3 lc rgb '#909090'"});
  } else {
    const int feasible = 2 + nf + nv + static_cast<int>(problem_.metrics.size());
    PlotCurve infeasible{"evaluations.csv", x, y, "infeasible evaluations",
                         "points pt 6 ps 0.4 lc rgb '#c0c0c0'"};
    infeasible.condition = "strcol(" + std::to_string(feasible) + ") eq 'false'";
    PlotCurve ok{"evaluations.csv", x, y, "feasible evaluations", "points pt 7 ps 0.3 lc rgb '#909090'"};
    ok.condition = "strcol(" + std::to_string(feasible) + ") eq 'true'";
    plot.curves.push_back(infeasible);
    plot.curves.push_back(ok);
  }
  const std::string front_colour = GnuplotQuote(PlotColour(0)), knee_colour = GnuplotQuote(PlotColour(1));
  if (spec_.objectives.size() >= 3) {
    PlotCurve front{"pareto.csv", nv + 1, nv + 2, "non-dominated (colour: third objective)",
                    "points pt 7 ps 1.2 palette"};
    front.color_column = nv + 3;
    plot.curves.push_back(front);
    plot.settings = "set cblabel " + GnuplotQuote(MetricLabel(spec_.objectives[2].metric)) +
                    " noenhanced\nset palette rgbformulae 33,13,10\n";
  } else {
    plot.curves.push_back({"pareto.csv", nv + 1, nv + 2, "non-dominated",
                           "linespoints pt 7 ps 0.8 lw 2 lc rgb " + front_colour});
  }
  plot.curves.push_back({"pareto_knee.csv", nv + 1, nv + 2, "knee", "points pt 9 ps 2.5 lc rgb " + knee_colour});
  if (verified_pareto_) {
    const int vx = VerificationColumn(spec_.objectives[0].metric + " nonlinear_estimate");
    const int vy = VerificationColumn(spec_.objectives[1].metric + " nonlinear_estimate");
    const int ex = VerificationColumn(spec_.objectives[0].metric + " monte_carlo_stderr");
    const int ey = VerificationColumn(spec_.objectives[1].metric + " monte_carlo_stderr");
    if (vx && vy && ex && ey) {
      PlotCurve c{"verification.csv", vx, vy, "nonlinear car (Monte Carlo), ±2 standard errors",
                  "xyerrorbars pt 4 ps 1.3 lw 1.5 lc rgb " + GnuplotQuote(PlotColour(2))};
      c.x_error_column = ex;
      c.error_column = ey;
      c.error_scale = 2;
      if (spec_.verify->correct) {
        // The linear front's points as the nonlinear car has them, and the corrected front.
        PlotCurve linear = c;
        linear.title = "linear front on the nonlinear car (Monte Carlo), ±2 standard errors";
        linear.condition = "strstrt(strcol(1), ' linear') > 0";
        c.title = "corrected front on the nonlinear car (Monte Carlo), ±2 standard errors";
        c.style = "xyerrorbars pt 5 ps 1.1 lw 1.5 lc rgb " + GnuplotQuote(PlotColour(3));
        c.condition = "strstrt(strcol(1), ' linear') == 0";
        plot.curves.push_back(linear);
      }
      plot.curves.push_back(c);
    }
  }
  if (!spec_.pareto_plot_all && have_range_) {
    for (int k = 0; k < 2; ++k) {
      // The verified points with their bars inside it too.
      const double lo = have_verified_range_ ? std::min(range_[k][0], verified_range_[k][0]) : range_[k][0];
      const double hi = have_verified_range_ ? std::max(range_[k][1], verified_range_[k][1]) : range_[k][1];
      const double margin = hi > lo ? 0.05 * (hi - lo) : 0.05 * std::max(std::abs(lo), 1e-300);
      plot.settings += std::string(k == 0 ? "set xrange [" : "set yrange [") + FormatNumber(lo - margin) +
                       ":" + FormatNumber(hi + margin) + "]\n";
    }
  }
  Plot(plot, "pareto");
}

StudyWriter::Feasibility StudyWriter::Finish() {
  Feasibility f;
  if (pareto_plot_) {
    QueueParetoPlot();
    pareto_plot_.reset();
  }
  if (spec_.kind == StudyKind::kOptimize) {
    f.feasible = infeasible_runs_.empty();
    if (!f.feasible && !spec_.for_each) {
      f.message = "no feasible design: no evaluation met the constraints; best_design.json holds "
                  "the least infeasible the optimizer found, marked \"feasible\": false, with " +
                  infeasible_runs_.front().second;
    } else if (!f.feasible) {
      std::string runs;
      for (const auto& [run, why] : infeasible_runs_) runs += (runs.empty() ? "" : "; ") + run + ": " + why;
      f.message = "no feasible design for " + std::to_string(infeasible_runs_.size()) + " of " +
                  std::to_string(spec_.for_each->values.size()) +
                  " runs (summary.json's runs mark them \"feasible\": false): " + runs;
    }
  } else if (!spec_.constraints.empty()) {
    f.feasible = any_feasible_;
    if (!f.feasible) {
      f.message = "no feasible design: no evaluation met the constraints";
      if (least_violation_) {
        const EvaluationRecord& r = *least_violation_;
        nlohmann::json least = {{"values", ValuesJson(r.values)}, {"metrics", MetricsJson(r.evaluation)}};
        least.update(FeasibilityJson(r.evaluation));
        least["design"] = DesignSpecAt(r.values, &r.fixed);
        f.summary["least_infeasible"] = least;
        f.message += "; the least infeasible (best_design.json, marked \"feasible\": false) has " +
                     ViolationText(r.evaluation);
        if (!wrote_best_) WriteBestDesign(r.values, r.evaluation, &r.fixed);
      }
    }
  }
  f.summary["feasible"] = f.feasible;
  if (!f.feasible) f.summary["infeasible"] = f.message;
  return f;
}

// ---- verification --------------------------------------------------------------------------

namespace {
// The per-metric columns of verification.csv, in order, and their units ("" : the metric's).
constexpr const char* kVerificationColumns[] = {"equivalent_linear", "band_limited_linear", "monte_carlo",
                                                "monte_carlo_stderr", "nonlinear_estimate", "deviation",
                                                "agrees"};
nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

int StudyWriter::VerificationColumn(const std::string& name) const {
  const auto it = std::find(verification_header_.begin(), verification_header_.end(), name);
  return it == verification_header_.end() ? 0 : static_cast<int>(it - verification_header_.begin()) + 1;
}

nlohmann::json StudyWriter::WriteVerification(const VerificationResult& result) {
  const StudyVerify& verify = *spec_.verify;
  const auto& fixed_paths = evaluator_.fixed_paths();
  const auto& variable_paths = evaluator_.variable_paths();
  CsvTable t;
  t.header = {"design"};
  const StudyDesigns& designs = evaluator_.designs();
  const bool scenarios = designs.scenario_count() > 0;
  if (scenarios) t.header.push_back("scenario");
  for (const auto& p : fixed_paths) t.header.push_back(p);
  for (const auto& p : variable_paths) t.header.push_back(p);
  // With a correction, each metric's bias too: what a corrected design's Monte Carlo is judged
  // against is the band-limited linear value plus it.
  const bool corrected = verify.correct;
  for (const std::string& m : verify.metrics) {
    for (const char* c : kVerificationColumns) {
      if (corrected && std::string(c) == "agrees") t.header.push_back(m + " bias");
      t.header.push_back(m + " " + c);
    }
  }
  for (const char* h : {"agrees", "realizations", "status", "reason", "wall_time", "source"}) t.header.push_back(h);
  nlohmann::json rows = nlohmann::json::array();
  long agreed = 0, failed = 0, unjudged_designs = 0;
  nlohmann::json disagreeing = nlohmann::json::array();
  for (const DesignVerification& v : result.designs) {
    std::vector<std::string> row{v.design.label};
    const std::string scenario = v.design.scenario >= 0 ? designs.scenario(v.design.scenario).name : "";
    if (scenarios) row.push_back(scenario);
    for (size_t k = 0; k < v.design.fixed.size(); ++k) row.push_back(DesignValueText(fixed_paths[k], v.design.fixed[k]));
    for (size_t k = 0; k < v.design.values.size(); ++k) row.push_back(DesignValueText(variable_paths[k], v.design.values[k]));
    nlohmann::json metrics = nlohmann::json::object();
    for (size_t k = 0; k < verify.metrics.size(); ++k) {
      const MetricCheck& c = v.metrics[k];
      for (double x : {c.equivalent_linear, c.band_limited_linear, c.monte_carlo, c.standard_error,
                       c.nonlinear_estimate, c.deviation}) {
        row.push_back(FormatNumber(x));
      }
      const double bias = k < v.design.bias.size() ? v.design.bias[k] : 0.0;
      if (corrected) row.push_back(FormatNumber(bias));
      row.push_back(!c.agrees ? "" : *c.agrees ? "true" : "false");
      metrics[verify.metrics[k]] = {{"equivalent_linear", NumberOrNull(c.equivalent_linear)},
                                    {"band_limited_linear", NumberOrNull(c.band_limited_linear)},
                                    {"monte_carlo", NumberOrNull(c.monte_carlo)},
                                    {"monte_carlo_stderr", NumberOrNull(c.standard_error)},
                                    {"nonlinear_estimate", NumberOrNull(c.nonlinear_estimate)},
                                    {"deviation", NumberOrNull(c.deviation)},
                                    {"bias", bias},
                                    {"agrees", c.agrees ? nlohmann::json(*c.agrees) : nlohmann::json()}};
    }
    row.push_back(v.ok && v.judged ? (v.agrees ? "true" : "false") : "");
    row.push_back(std::to_string(v.realizations));
    row.push_back(v.ok ? "ok" : "failed");
    row.push_back(v.reason);
    row.push_back(FormatNumber(v.wall_time));
    row.push_back(v.from_store ? "store" : "computed");
    t.AddRow(std::move(row));
    if (v.ok && v.judged && v.agrees) ++agreed;
    if (v.ok && !v.judged) ++unjudged_designs;
    if (!v.ok) ++failed;
    if (v.ok && v.judged && !v.agrees) disagreeing.push_back(v.design.label);
    nlohmann::json entry = {{"design", v.design.label}, {"values", ValuesJson(v.design.values)},
                            {"status", v.ok ? "ok" : "failed"},
                            {"agrees", v.ok && v.judged ? nlohmann::json(v.agrees) : nlohmann::json()},
                            {"metrics", metrics}};
    if (scenarios) entry["scenario"] = scenario;
    if (!fixed_paths.empty()) {
      nlohmann::json fixed = nlohmann::json::object();
      for (size_t k = 0; k < fixed_paths.size(); ++k) fixed[fixed_paths[k]] = DesignValueJson(fixed_paths[k], v.design.fixed[k]);
      entry["fixed"] = fixed;
    }
    if (!v.ok) entry["reason"] = v.reason;
    rows.push_back(entry);
  }
  WriteCsv(File("verification.csv"), t);
  verification_header_ = t.header;
  CsvTable units;
  units.header = {"column", "unit"};
  for (size_t col = 0; col < t.header.size(); ++col) {
    const std::string& name = t.header[col];
    std::string unit;
    const size_t first = scenarios ? 2 : 1;
    if (col >= first && col < first + fixed_paths.size() + variable_paths.size()) {
      unit = VariableUnit(name);
    } else if (name == "wall_time") {
      unit = "s";
    } else if (name.front() == '/') {
      const size_t space = name.rfind(' ');
      const std::string what = name.substr(space + 1);
      unit = what == "deviation" ? "-" : what == "agrees" ? "" : MetricUnit(name.substr(0, space));
    }
    units.AddRow({name, unit});
  }
  WriteCsv(File("verification_units.csv"), units);

  // The verified designs on the figures: simulated values with bars of two standard errors.
  if (spec_.kind == StudyKind::kPareto && spec_.objectives.size() >= 2) {
    verified_pareto_ = true;
    // The figure's axes span the verified points with their bars too.
    const auto at = [&](const std::string& metric) {
      return static_cast<size_t>(std::find(verify.metrics.begin(), verify.metrics.end(), metric) - verify.metrics.begin());
    };
    const size_t k[2] = {at(spec_.objectives[0].metric), at(spec_.objectives[1].metric)};
    for (const DesignVerification& v : result.designs) {
      if (!v.ok || k[0] >= v.metrics.size() || k[1] >= v.metrics.size()) continue;
      const MetricCheck* c[2] = {&v.metrics[k[0]], &v.metrics[k[1]]};
      if (!std::isfinite(c[0]->nonlinear_estimate + c[0]->standard_error + c[1]->nonlinear_estimate +
                         c[1]->standard_error)) {
        continue;
      }
      for (int a = 0; a < 2; ++a) {
        const double lo = c[a]->nonlinear_estimate - 2 * c[a]->standard_error;
        const double hi = c[a]->nonlinear_estimate + 2 * c[a]->standard_error;
        verified_range_[a][0] = have_verified_range_ ? std::min(verified_range_[a][0], lo) : lo;
        verified_range_[a][1] = have_verified_range_ ? std::max(verified_range_[a][1], hi) : hi;
      }
      have_verified_range_ = true;
    }
  }
  for (const SweepFigure& f : spec_.figures) {
    const int y = VerificationColumn(f.y + " nonlinear_estimate"), x = VerificationColumn(f.x);
    if (!y || !x) continue;
    for (QueuedPlot& q : queued_plots_) {
      if (q.file != File(FigureFile(f.name))) continue;
      PlotCurve c{"verification.csv", x, y, "nonlinear car (Monte Carlo) at the best point, ±2 standard errors",
                  "yerrorbars pt 4 ps 1.6 lw 2 lc rgb " + GnuplotQuote(PlotColour(6))};
      c.error_column = VerificationColumn(f.y + " monte_carlo_stderr");
      c.y_scale = f.y_scale;
      c.error_scale = 2;
      q.plot.curves.push_back(c);
    }
  }

  nlohmann::json tolerance = {{"standard_errors", verify.standard_errors}, {"relative", verify.relative}};
  nlohmann::json unjudged = nlohmann::json::object();
  for (const std::string& m : verify.metrics) {
    if (const std::string why = UnjudgedReason(verify, m); !why.empty()) unjudged[m] = why;
  }
  return {{"monte_carlo", verify.monte_carlo_block},
          {"tolerance", tolerance},
          {"rule", "a metric agrees when its Monte Carlo value lies within " + FormatNumber(verify.standard_errors) +
                       " standard errors or within " + FormatNumber(100 * verify.relative) +
                       " % of the band-limited linear value (the same closed loop on the simulation's road)"},
          {"metrics", verify.metrics},
          {"not_judged", unjudged},
          {"file", "verification.csv"},
          {"designs_verified", result.designs.size()},
          {"agreed", agreed},
          {"disagreed", disagreeing.size()},
          {"not_judged_designs", unjudged_designs},
          {"failed", failed},
          {"disagreeing", disagreeing},
          {"computed", result.computed},
          {"from_store", result.from_store},
          {"wall_time", result.wall_time},
          {"designs", rows}};
}

nlohmann::json StudyWriter::WriteCorrection(const std::vector<CorrectedRun>& runs) {
  const StudyVerify& verify = *spec_.verify;
  const auto& fixed_paths = evaluator_.fixed_paths();
  CsvTable t;
  t.header = {"run"};
  for (const auto& p : fixed_paths) t.header.push_back(p);
  t.header.push_back("iteration");
  for (const auto& v : spec_.variables) t.header.push_back(v.path);
  for (const std::string& m : verify.metrics) {
    for (const char* c : {"equivalent_linear", "band_limited_linear", "monte_carlo", "monte_carlo_stderr",
                          "nonlinear_estimate", "bias"}) {
      t.header.push_back(m + " " + c);
    }
  }
  t.header.push_back("feasible_simulated");
  t.header.push_back("chosen");
  nlohmann::json entries = nlohmann::json::array();
  const double tolerance = spec_.optimizer.constraint_tolerance;
  for (const CorrectedRun& run : runs) {
    const MappingResult& m = run.mapping;
    nlohmann::json iterations = nlohmann::json::array();
    for (size_t k = 0; k < m.iterates.size(); ++k) {
      const MappingIterate& it = m.iterates[k];
      std::vector<std::string> row{run.label};
      for (size_t j = 0; j < run.fixed.size(); ++j) row.push_back(DesignValueText(fixed_paths[j], run.fixed[j]));
      row.push_back(std::to_string(k));
      const std::vector<double> x(it.x.data(), it.x.data() + it.x.size());
      for (size_t j = 0; j < x.size(); ++j) row.push_back(DesignValueText(spec_.variables[j].path, x[j]));
      nlohmann::json linear = nlohmann::json::object(), band = nlohmann::json::object(),
                     simulated = nlohmann::json::object(), errors = nlohmann::json::object(),
                     estimate = nlohmann::json::object(), bias = nlohmann::json::object();
      const DesignVerification* sim = k < run.simulations.size() ? &run.simulations[k] : nullptr;
      for (size_t j = 0; j < verify.metrics.size(); ++j) {
        const std::string& metric = verify.metrics[j];
        const int i = problem_.MetricIndex(metric);
        const double el = it.model.ok ? it.model.metrics[i] : kNaN;
        const bool have = sim && sim->ok && j < sim->metrics.size();
        const double bl = have ? sim->metrics[j].band_limited_linear : kNaN;
        const double mc = have ? sim->metrics[j].monte_carlo : kNaN;
        const double se = have ? sim->metrics[j].standard_error : kNaN;
        const double ne = it.truth.ok ? it.truth.metrics[i] : kNaN;
        const double b = it.bias.size() ? it.bias[i] : 0.0;
        for (double v : {el, bl, mc, se, ne, b}) row.push_back(FormatNumber(v));
        linear[metric] = NumberOrNull(el);
        band[metric] = NumberOrNull(bl);
        simulated[metric] = NumberOrNull(mc);
        errors[metric] = NumberOrNull(se);
        estimate[metric] = NumberOrNull(ne);
        bias[metric] = b;
      }
      // Judged on what was corrected: a Pareto point's levels of the other objectives too.
      const bool feasible = IsFeasible(run.model, it.Combined(), tolerance);
      row.push_back(feasible ? "true" : "false");
      row.push_back(static_cast<int>(k) == m.chosen ? "true" : "false");
      t.AddRow(std::move(row));
      iterations.push_back({{"iteration", k}, {"values", ValuesJson(x)}, {"equivalent_linear", linear},
                            {"band_limited_linear", band}, {"monte_carlo", simulated},
                            {"monte_carlo_stderr", errors}, {"nonlinear_estimate", estimate},
                            {"bias", bias}, {"feasible_simulated", feasible}});
    }
    const MappingIterate& chosen = m.iterates[static_cast<size_t>(m.chosen)];
    const std::vector<double> x(chosen.x.data(), chosen.x.data() + chosen.x.size());
    const std::vector<double> x0(m.iterates.front().x.data(), m.iterates.front().x.data() + m.iterates.front().x.size());
    const std::vector<double>* fixed = run.fixed.empty() ? nullptr : &run.fixed;
    nlohmann::json entry = {{"run", run.label},
                            {"settled", m.settled},
                            {"message", m.message},
                            {"chosen_iteration", m.chosen},
                            {"corrected_optimizations", m.iterates.size() - 1},
                            {"optimum", {{"values", ValuesJson(x)}, {"design", DesignSpecAt(x, fixed)}}},
                            {"linear_optimum", {{"values", ValuesJson(x0)}, {"design", DesignSpecAt(x0, fixed)}}},
                            {"iterations", iterations}};
    entry["optimum"].update(FeasibilityJson(chosen.Combined()));
    entries.push_back(entry);
    if (!m.settled || !IsFeasible(run.model, chosen.Combined(), tolerance)) {
      warnings_.push_back("correction: " + run.label + ": " + m.message);
    }
    if (run.best) {
      nlohmann::json best = DesignSpecAt(x);
      const nlohmann::json f = FeasibilityJson(chosen.Combined());
      if (!spec_.constraints.empty()) {
        best["feasible"] = f["feasible"];
        best["constraint_violation"] = f["constraint_violation"];
      }
      best["corrected"] = {{"method", "output space mapping on the Monte Carlo bias"},
                           {"settled", m.settled},
                           {"nonlinear_estimate", iterations[static_cast<size_t>(m.chosen)]["nonlinear_estimate"]},
                           {"monte_carlo_stderr", iterations[static_cast<size_t>(m.chosen)]["monte_carlo_stderr"]},
                           {"linear_optimum", "linear_optimum.json"}};
      WriteFileAtomically(File("best_design.json"), best.dump(2) + "\n");
      nlohmann::json linear = DesignSpecAt(x0);
      if (!spec_.constraints.empty()) {
        const nlohmann::json g = FeasibilityJson(m.iterates.front().model);
        linear["feasible"] = g["feasible"];
        linear["constraint_violation"] = g["constraint_violation"];
      }
      WriteFileAtomically(File("linear_optimum.json"), linear.dump(2) + "\n");
    }
  }
  WriteCsv(File("correction.csv"), t);
  return {{"method", "output space mapping: re-optimize the equivalent linearization plus the bias of the "
                     "last iterate (Monte Carlo minus band-limited linear), with the same seeds at every iterate"},
          {"max_iterations", verify.max_iterations},
          {"file", "correction.csv"},
          {"runs", entries}};
}

nlohmann::json StudyWriter::Units() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto* paths : {&evaluator_.fixed_paths(), &evaluator_.variable_paths()}) {
    for (const std::string& p : *paths) {
      if (const std::string unit = VariableUnit(p); !unit.empty()) out[p] = unit;
    }
  }
  for (const std::string& m : problem_.metrics) {
    if (const std::string unit = MetricUnit(m); !unit.empty() && !out.contains(m)) out[m] = unit;
  }
  return out;
}

void StudyWriter::WriteSummary(const nlohmann::json& summary) {
  WriteFileAtomically(File("summary.json"), summary.dump(2) + "\n");
}

}  // namespace halfcar
