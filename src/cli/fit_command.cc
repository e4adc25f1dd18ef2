// halfcar fit FIT.json [-o FILE] [--plot-dir DIR]: Bouc–Wen parameters from measured loops.
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "fitting/bouc_wen_fit.h"
#include "report/fit_report.h"
#include "spec/fit_spec.h"
#include "report/loop_plot.h"
#include "spec/json_reader.h"
#include "report/result_writer.h"

namespace halfcar {

namespace {

struct FitArguments {
  std::string spec_file;
  std::string output;
  std::string plot_dir;
  bool no_plots = false;
};

int RunFit(const FitArguments& args) {
  namespace fs = std::filesystem;
  const nlohmann::json spec_json = ReadJsonFile(args.spec_file);
  const std::string base_dir = fs::path(args.spec_file).parent_path().string();
  const FitSpec spec = ParseFitSpec(spec_json, base_dir);
  const std::vector<LoopData> loops = ReadLoops(spec);
  const FitResult result = FitBoucWen(loops, spec.options);

  // Plots go next to the result file (or to --plot-dir); plot paths in the result are
  // relative to the result file's directory.
  std::vector<std::string> plots(loops.size()), warnings;
  fs::path plot_dir = args.plot_dir.empty() ? fs::path(args.output).parent_path() : fs::path(args.plot_dir);
  const bool want_plots = !args.no_plots && !(args.output.empty() && args.plot_dir.empty());
  if (want_plots) {
    std::error_code ec;
    if (!plot_dir.empty()) fs::create_directories(plot_dir, ec);
    const std::string stem = args.output.empty() ? "fit" : fs::path(args.output).stem().string();
    const fs::path result_dir = fs::path(args.output).parent_path();
    for (size_t l = 0; l < loops.size(); ++l) {
      const fs::path png = plot_dir / (stem + "_loop" + std::to_string(l + 1) + ".png");
      const PlotOutcome outcome = WriteLoopPlot(
          loops[l], result.model_force[l], png.string(),
          "loop " + std::to_string(l + 1) + ": " + spec.loops[l].file);
      if (outcome.written) {
        plots[l] = args.output.empty() ? png.string()
                                       : fs::relative(png, result_dir.empty() ? "." : result_dir).string();
      } else {
        warnings.push_back(outcome.message);
      }
    }
  }
  for (const auto& w : result.warnings) std::cerr << "halfcar fit: warning: " << w << "\n";
  for (const auto& w : warnings) std::cerr << "halfcar fit: warning: " << w << "\n";
  WriteJsonResult(FitReportJson(spec, spec_json, result, plots, warnings), args.output);
  return 0;
}

}  // namespace

Command RegisterFitCommand(CLI::App& parent) {
  auto args = std::make_shared<FitArguments>();
  CLI::App* app = parent.add_subcommand(
      "fit", "Fit Bouc-Wen spring parameters to measured force-displacement loops (CSV)");
  app->add_option("spec", args->spec_file, "FIT.json naming the loop files and fit settings")
      ->required();
  app->add_option("-o,--output", args->output, "result JSON file (default: stdout)");
  app->add_option("--plot-dir", args->plot_dir,
                  "directory for the loop plots (default: next to the result file)");
  app->add_flag("--no-plots", args->no_plots, "do not draw the loop plots");
  return {app, [args] { return RunFit(*args); }};
}

}  // namespace halfcar
