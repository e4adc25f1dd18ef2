// halfcar fit FIT.json [-o FILE] [--plot-dir DIR] [--plot-format svg|png]: Bouc–Wen parameters
// from measured loops.
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "report/chart_library.h"
#include "report/documents.h"
#include "report/fit_html_report.h"
#include "report/result_writer.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {

struct FitArguments {
  std::string spec_file;
  std::string output;
  std::string plot_dir;
  std::string plot_format = "svg";
  bool no_plots = false;
  bool no_report = false;
};

int RunFit(const FitArguments& args) {
  namespace fs = std::filesystem;
  // Plots go next to the result file (or to --plot-dir); plot paths in the result are
  // relative to the result file's directory.
  FitPlotOptions plots;
  plots.draw = !args.no_plots && !(args.output.empty() && args.plot_dir.empty());
  plots.dir = args.plot_dir.empty() ? fs::path(args.output).parent_path().string() : args.plot_dir;
  plots.stem = args.output.empty() ? "fit" : fs::path(args.output).stem().string();
  plots.format = *FigureFormatFromName(args.plot_format);  // checked by the option
  if (!args.output.empty()) plots.relative_to = fs::path(args.output).parent_path().string();
  // report.html where the plots go (beside the result file, or in --plot-dir); none when the
  // result goes to stdout alone.
  const bool report = !args.no_report && !(args.output.empty() && args.plot_dir.empty());
  if (report) RequireChartLibrary();  // before the fit writes anything
  const std::string base_dir = fs::path(args.spec_file).parent_path().string();
  const FitRun run = FitDocument(ReadJsonFile(args.spec_file), base_dir, plots);
  for (const auto& w : run.warnings) std::cerr << "halfcar fit: warning: " << w << "\n";
  WriteJsonResult(run.document, args.output);
  if (report) {
    WriteFitReport((fs::path(plots.dir.empty() ? "." : plots.dir) / "report.html").string(), run.document,
                   run.loops, run.model_force);
  }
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
  app->add_option("--plot-format", args->plot_format,
                  "loop plot file format: svg (vector, the default) or png")
      ->check(CLI::IsMember({"svg", "png"}));
  app->add_flag("--no-plots", args->no_plots, "do not draw the loop plots");
  app->add_flag("--no-report", args->no_report,
                "do not write report.html (the fit in one page, beside the plots)");
  return {app, [args] { return RunFit(*args); }};
}

}  // namespace halfcar
