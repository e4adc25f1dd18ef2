#include "study/monte_carlo_points.h"

#include "report/evaluation_report.h"
#include "report/simulation_report.h"
#include "simulation/design_simulation.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "study/progress.h"

namespace halfcar {

namespace {

// The simulation's settings as they enter the results (thread count does not).
nlohmann::json KeyBlock(const StudySpec& spec) {
  nlohmann::json block = spec.monte_carlo_block;
  if (block.is_object()) block.erase("threads");
  return block;
}

nlohmann::json Simulate(const StudySpec& spec, const DesignSpec& design, FirstRealization* first) {
  const DesignSimulation s = SimulateDesign(design.design, design.linearization,
                                            spec.monte_carlo_options, nullptr, first);
  const RmsStatistics& statistics = s.monte_carlo.statistics;
  return {{"rms", OutputTreeToJson(statistics.rms)},
          {"rms_stderr", OutputTreeToJson(statistics.standard_error)},
          {"equivalent_linear", RmsToJson(s.linear.response)},
          {"band_limited_linear", RmsToJson(s.band_limited)},
          {"realizations", statistics.realizations},
          {"wall_time", s.monte_carlo.wall_time}};
}

}  // namespace

MonteCarloPoints RunMonteCarloPoints(const StudySpec& spec, EvaluationStore& store,
                                     bool want_road_psd, bool progress) {
  const MonteCarloFigures& mc = *spec.monte_carlo;
  MonteCarloPoints out;
  const long total = static_cast<long>(mc.x_values.size() * mc.series_values.size());
  Progress report("monte carlo", total, progress);
  for (double series : mc.series_values) {
    for (double x : mc.x_values) {
      const nlohmann::json design_json = ApplyVariables(spec.design, {mc.x, mc.series}, {x, series});
      const std::string key = "monte_carlo " + CanonicalDesignText({{"design", design_json},
                                                                    {"monte_carlo", KeyBlock(spec)}});
      const bool keep_first = want_road_psd && out.points.empty();
      MonteCarloPoint point{x, series, {}};
      if (auto stored = store.Find(key); stored && stored->ok && !keep_first) {
        point.result = nlohmann::json::parse(stored->output);
        ++out.from_store;
      } else {
        const DesignSpec design = ParseDesignSpec(design_json, spec.base_dir);
        if (keep_first) {
          out.first.emplace();
          out.first_design = design.design;
        }
        point.result = Simulate(spec, design, keep_first ? &*out.first : nullptr);
        store.Put(key, {true, "", point.result.dump(), point.result.value("wall_time", 0.0)});
        ++out.computed;
      }
      out.points.push_back(std::move(point));
      report.Update(static_cast<long>(out.points.size()), 0);
    }
  }
  report.Finish(static_cast<long>(out.points.size()), 0);
  return out;
}

}  // namespace halfcar
