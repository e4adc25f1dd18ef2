#include "study/monte_carlo_figures.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/errors.h"
#include "report/csv_table.h"
#include "report/evaluation_report.h"
#include "report/plots.h"
#include "report/simulation_report.h"
#include "simulation/design_simulation.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "study/progress.h"

namespace halfcar {

namespace {

namespace fs = std::filesystem;

// The simulation's settings as they enter the results (thread count does not).
nlohmann::json KeyBlock(const StudySpec& spec) {
  nlohmann::json block = spec.monte_carlo_block;
  if (block.is_object()) block.erase("threads");
  return block;
}

nlohmann::json Simulate(const StudySpec& spec, const nlohmann::json& design_json,
                        bool with_psd, const std::string& psd_dir) {
  const DesignSpec design = ParseDesignSpec(design_json, spec.base_dir);
  const MonteCarloOptions& mc = spec.monte_carlo_options;
  FirstRealization first;
  const DesignSimulation s = SimulateDesign(design.design, design.linearization, mc, nullptr,
                                            with_psd ? &first : nullptr);
  if (with_psd) WriteHistories(psd_dir, design.design, mc, first);
  const RmsStatistics& statistics = s.monte_carlo.statistics;
  return {{"rms", OutputVectorToJson(statistics.rms)},
          {"rms_stderr", OutputVectorToJson(statistics.standard_error)},
          {"equivalent_linear", RmsToJson(s.linear.response)},
          {"band_limited_linear", RmsToJson(s.band_limited)},
          {"realizations", statistics.realizations},
          {"wall_time", s.monte_carlo.wall_time}};
}

double At(const nlohmann::json& doc, const std::string& tree, const std::string& rms_pointer) {
  // rms_pointer is /rms/...; the same path below `tree`.
  const auto v = ReadMetric(doc, "/" + tree + rms_pointer.substr(4));
  return v ? *v : std::nan("");
}

}  // namespace

MonteCarloFiguresResult RunMonteCarloFigures(const StudySpec& spec, EvaluationStore& store,
                                             const std::string& dir, bool plots, bool progress) {
  const MonteCarloFigures& mc = *spec.monte_carlo;
  MonteCarloFiguresResult out;
  const long total = static_cast<long>(mc.x_values.size() * mc.series_values.size());
  Progress report("monte carlo", total, progress);
  std::vector<std::vector<nlohmann::json>> results(mc.series_values.size());
  nlohmann::json points = nlohmann::json::array();
  bool psd_pending = !mc.psd_figure.empty();
  for (size_t s = 0; s < mc.series_values.size(); ++s) {
    for (size_t i = 0; i < mc.x_values.size(); ++i) {
      const nlohmann::json design =
          ApplyVariables(spec.design, {mc.x, mc.series}, {mc.x_values[i], mc.series_values[s]});
      const std::string key =
          "monte_carlo " + CanonicalDesignText({{"design", design}, {"monte_carlo", KeyBlock(spec)}});
      nlohmann::json result;
      const bool want_psd = psd_pending && !fs::exists(fs::path(dir) / (mc.psd_figure + ".csv"));
      if (auto stored = store.Find(key); stored && stored->ok && !want_psd) {
        result = nlohmann::json::parse(stored->output);
        ++out.from_store;
      } else {
        // Road PSD of the first simulated design's first realization (paper Fig. 9).
        const fs::path scratch = fs::path(dir) / ".monte_carlo_histories";
        if (want_psd) fs::create_directories(scratch);
        result = Simulate(spec, design, want_psd, scratch.string());
        if (want_psd) {
          fs::rename(scratch / "road_psd.csv", fs::path(dir) / (mc.psd_figure + ".csv"));
          fs::remove_all(scratch);
        }
        store.Put(key, {true, "", result.dump(), result.value("wall_time", 0.0)});
        ++out.computed;
      }
      psd_pending = false;
      ++out.simulations;
      report.Update(out.simulations, 0);
      results[s].push_back(result);
      points.push_back({{mc.x, mc.x_values[i]}, {mc.series, mc.series_values[s]}, {"result", result}});
    }
  }
  report.Finish(out.simulations, 0);

  for (const auto& f : mc.figures) {
    CsvTable t;
    t.header.push_back(mc.x);
    for (double sv : mc.series_values) {
      const std::string tag = " @ " + mc.series + "=" + FormatNumber(sv);
      for (const char* what : {"equivalent_linear", "band_limited_linear", "monte_carlo", "monte_carlo_stderr"}) {
        t.header.push_back(f.y + " " + what + tag);
      }
    }
    for (size_t i = 0; i < mc.x_values.size(); ++i) {
      std::vector<std::string> row{FormatNumber(mc.x_values[i])};
      for (size_t s = 0; s < mc.series_values.size(); ++s) {
        const nlohmann::json& r = results[s][i];
        for (const char* tree : {"equivalent_linear", "band_limited_linear", "rms", "rms_stderr"}) {
          row.push_back(FormatNumber(At(r, tree, f.y) * f.y_scale));
        }
      }
      t.AddRow(std::move(row));
    }
    WriteCsv((fs::path(dir) / (f.name + ".csv")).string(), t);
    if (!plots) continue;
    CsvTable two_se = t;  // error bars of +-2 standard errors (~95 %)
    for (auto& row : two_se.rows) {
      for (size_t k = 4; k < row.size(); k += 4) row[k] = FormatNumber(2 * std::stod(row[k]));
    }
    WriteCsv((fs::path(dir) / (f.name + "_2se.csv")).string(), two_se);
    PlotSpec plot{f.title, f.x_label, f.y_label, {}, false, false, "top left", ""};
    const char* dashes[] = {"dt 1", "dt 2", "dt 3", "dt 4"};
    for (size_t s = 0; s < mc.series_values.size(); ++s) {
      const int base = 2 + 4 * static_cast<int>(s);
      const std::string label = f.series_label + " = " + FormatNumber(mc.series_values[s]);
      const std::string color = s == 0 ? "'#1f77b4'" : s == 1 ? "'#d62728'" : "'#2ca02c'";
      plot.curves.push_back({f.name + ".csv", 1, base, "equivalent linearization, " + label,
                             std::string("lines lw 2 ") + dashes[s % 4] + " lc rgb " + color});
      plot.curves.push_back({f.name + ".csv", 1, base + 1, "band-limited linear (100 Hz), " + label,
                             std::string("lines lw 1 dt 3 lc rgb ") + color});
      // Simulated rms with +- 2 standard errors.
      PlotCurve sim{f.name + "_2se.csv", 1, base + 2, "Monte Carlo (+-2 s.e.), " + label,
                    std::string("yerrorbars pt ") + (s == 0 ? "7" : "3") + " ps 1.3 lc rgb " + color,
                    base + 3};
      plot.curves.push_back(sim);
    }
    PlotOutcome o = WritePlot(plot, (fs::path(dir) / (f.name + ".png")).string());
    if (!o.written) out.warnings.push_back(o.message);
  }
  if (!mc.psd_figure.empty() && plots && fs::exists(fs::path(dir) / (mc.psd_figure + ".csv"))) {
    const std::string csv = mc.psd_figure + ".csv";
    PlotSpec plot{"Fig. 9: simulated and target PSD of the road profile (front wheel)",
                  "frequency [Hz]", "road displacement PSD [m^2/(rad/s)], one-sided",
                  {{csv, 1, 3, "simulated (Welch)", "lines lw 1 lc rgb '#1f77b4'"},
                   {csv, 1, 4, "target 2 c V / omega^2", "lines lw 2 dt 2 lc rgb '#d62728'"}},
                  true, true, "top right", "set xrange [0.1:100]"};
    PlotOutcome o = WritePlot(plot, (fs::path(dir) / (mc.psd_figure + ".png")).string());
    if (!o.written) out.warnings.push_back(o.message);
  }
  out.summary = {{"settings", spec.monte_carlo_block},
                 {"simulations", out.simulations},
                 {"computed", out.computed},
                 {"from_store", out.from_store},
                 {"points", points}};
  return out;
}

}  // namespace halfcar
