#include "report/documents.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "base/errors.h"
#include "base/number_rule.h"
#include "base/parallel_for.h"
#include "fitting/bouc_wen_fit.h"
#include "fitting/fit_plausibility.h"
#include "report/evaluation_report.h"
#include "report/fit_report.h"
#include "report/loop_plot.h"
#include "report/simulation_report.h"
#include "solver/plausibility.h"
#include "spec/design_pointer.h"
#include "spec/fit_spec.h"
#include "spec/monte_carlo_spec.h"

namespace halfcar {

nlohmann::json EvaluateDocument(const nlohmann::json& spec, const std::string& base_dir,
                                const std::vector<std::string>& gradient,
                                const std::string& gradient_option,
                                const std::vector<std::string>& gradient_of,
                                const std::string& gradient_of_option) {
  // Blocks used by other commands may sit in the same file.
  const DesignSpec design =
      ParseDesignSpec(spec, base_dir, {"monte_carlo", "name", "feasible", "constraint_violation", "corrected"});
  const std::vector<DesignParameter> parameters =
      ResolveGradientPointers(gradient, design.design, gradient_option);
  if (!gradient_of.empty()) {
    if (parameters.empty()) {
      throw GradientPointerError(gradient_of_option + ": \"" + gradient_of.front() +
                                     "\" needs the fields to differentiate along (" + gradient_option + ")",
                                 gradient_of.front());
    }
    const std::shared_ptr<const OutputLayout> layout = LayoutOf(ShapeOf(design.design));
    for (const std::string& pointer : gradient_of) {
      const std::optional<int> entry = layout->Find(pointer);
      const std::vector<int>& rows = layout->differentiable();
      if (!entry || std::find(rows.begin(), rows.end(), *entry) == rows.end()) {
        throw GradientPointerError(
            NotAllowed(gradient_of_option, "\"" + pointer + "\"",
                       "a differentiable output of this design, e.g. /comfort/cg/total_value, "
                       "/road_holding/front/dynamic_load_coefficient (docs/spec.md)"),
            pointer);
      }
    }
  }
  const DesignEvaluation evaluation =
      EvaluateDesign(design.design, design.linearization, parameters, gradient_of);
  // The echo records the spring values used, not only where they came from.
  nlohmann::json document = EvaluationToJson(evaluation, InlineFittedSprings(spec, base_dir));
  document["warnings"] = PlausibilityWarnings(design.design, evaluation);
  return document;
}

SimulationSpec ReadSimulationSpec(const nlohmann::json& spec, const std::string& base_dir) {
  SimulationSpec parsed;
  ObjectReader root(spec, "");
  parsed.design = ReadDesignSpec(root, base_dir);
  parsed.monte_carlo = ReadMonteCarloBlock(root);
  // A study's best design may be simulated as it is: its name, feasibility and correction
  // annotations.
  for (const char* key : {"name", "feasible", "constraint_violation", "corrected"}) root.Find(key);
  root.Finish();
  parsed.base_dir = base_dir;
  return parsed;
}

SimulationRun SimulateDocument(const SimulationSpec& parsed, const nlohmann::json& spec,
                               bool histories, const MonteCarloProgressCallback& progress) {
  SimulationRun run;
  if (const std::string problem = parsed.monte_carlo.HistoryLimitProblem();
      histories && !problem.empty()) {
    throw InputError("histories: " + problem);
  }
  if (histories) run.first.emplace();
  const DesignSpec& d = parsed.design;
  const DesignSimulation simulation = SimulateDesign(
      d.design, d.linearization, parsed.monte_carlo, progress, run.first ? &*run.first : nullptr);
  run.document = SimulationToJson(d.design, parsed.monte_carlo, simulation,
                                  InlineFittedSprings(spec, parsed.base_dir));
  // One process here; `mpirun halfcar simulate` records its ranks the same way.
  run.document["parallel"] = {{"ranks", 1}, {"threads_per_rank", simulation.monte_carlo.threads}};
  return run;
}

FitRun FitDocument(const nlohmann::json& spec_json, const std::string& base_dir,
                   const FitPlotOptions& plots) {
  namespace fs = std::filesystem;
  const FitSpec spec = ParseFitSpec(spec_json, base_dir);
  const std::vector<LoopData> loops = ReadLoops(spec);
  const FitResult result = FitBoucWen(loops, spec.options);

  std::vector<std::string> plot_files(loops.size()), plot_warnings;
  if (plots.draw) {
    std::error_code ec;
    if (!plots.dir.empty()) fs::create_directories(plots.dir, ec);
    // One gnuplot process per loop, all at once (a thread each only waits for its process):
    // drawing them one after the other was a third of a fit's wall time, and two at a time
    // left a core idle while the last one drew. Outcomes are taken in loop order.
    const auto figure = [&](size_t l) {
      return fs::path(plots.dir) / (plots.stem + "_loop" + std::to_string(l + 1) + "." +
                                    FileExtension(plots.format));
    };
    std::vector<PlotOutcome> outcomes(loops.size());
    const int processes = static_cast<int>(std::min<size_t>(loops.size(), 8));
    ParallelFor(static_cast<long>(loops.size()), processes, [&](long i) {
      const size_t l = static_cast<size_t>(i);
      // The title carries the loop's fit quality, so that a figure alone says how good it is.
      const FitQuality& q = result.loop_quality[l];
      char quality[96];
      std::snprintf(quality, sizeof quality, " (RMSE %.4g N, R² %.4f)", q.rmse, q.r2);
      outcomes[l] = WriteLoopPlot(loops[l], result.model_force[l], figure(l).string(),
                                  "loop " + std::to_string(l + 1) + ": " + spec.loops[l].file + quality,
                                  plots.format);
    });
    for (size_t l = 0; l < loops.size(); ++l) {
      const PlotOutcome& outcome = outcomes[l];
      const fs::path file = figure(l);
      if (!outcome.written) {
        plot_warnings.push_back(outcome.message);
      } else if (plots.relative_to) {
        plot_files[l] =
            fs::relative(file, plots.relative_to->empty() ? "." : *plots.relative_to).string();
      } else {
        plot_files[l] = file.string();
      }
    }
  }
  // Plausibility (units) first, then the plots'.
  std::vector<std::string> warnings = FitPlausibilityWarnings(loops, result);
  warnings.insert(warnings.end(), plot_warnings.begin(), plot_warnings.end());
  FitRun run;
  run.document = FitReportJson(spec, spec_json, result, plot_files, warnings);
  run.warnings = result.warnings;
  run.warnings.insert(run.warnings.end(), warnings.begin(), warnings.end());
  run.loops = loops;
  run.model_force = result.model_force;
  return run;
}

}  // namespace halfcar
