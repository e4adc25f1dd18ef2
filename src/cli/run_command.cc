// halfcar run STUDY [--out DIR]; under mpirun, spread over the job's ranks.
#include <exception>
#include <iostream>
#include <optional>

#include "base/errors.h"
#include "cli/command.h"
#include "study/study_runner.h"
#include "study/study_tasks.h"

namespace halfcar {

namespace {
struct RunCommandOptions {
  std::string study_file;
  std::string out_dir;
  bool no_plots = false;
  bool no_report = false;
  std::string plot_format = "png";
  bool quiet = false;
  int threads = 0;
};

int Report(const StudySpec& spec, const RunCommandOptions& options, const RunResult& r) {
  for (const auto& w : r.warnings) std::cerr << "halfcar run: warning: " << w << "\n";
  const std::string dir = options.out_dir.empty() ? DefaultOutputDirectory(spec) : options.out_dir;
  std::cout << "halfcar run: " << spec.name << ": " << r.evaluations << " evaluations ("
            << r.computed << " computed, " << r.from_store << " from the store, " << r.repeated
            << " repeated, " << r.failed << " failed) in " << r.summary.value("wall_time", 0.0)
            << " s; results in " << dir << "\n";
  if (!r.feasible) {
    // The study ran to its end, but what it found does not meet its constraints.
    std::cerr << "halfcar run: " << spec.name << ": infeasible: " << OneLine(r.infeasibility) << "\n";
    return kExitInfeasible;
  }
  return 0;
}

RunOptions MakeRunOptions(const RunCommandOptions& options) {
  RunOptions run;
  run.out_dir = options.out_dir;
  run.plots = !options.no_plots;
  run.report = !options.no_report;
  run.plot_format = *FigureFormatFromName(options.plot_format);  // checked by the option
  run.progress = !options.quiet;
  run.threads = options.threads;
  return run;
}

// Every rank reads the study (the others need its design directory and Monte Carlo
// settings); rank 0 runs it with an executor over all ranks, the others serve that executor.
int RunOnCluster(const RunCommandOptions& options, const Cluster& cluster) {
  std::optional<StudySpec> spec;
  std::exception_ptr error;
  try {
    spec = LoadStudySpec(options.study_file);
  } catch (...) {
    error = std::current_exception();
  }
  const ClusterAgreement agreed = cluster.Agree(!error);
  if (error) {
    if (cluster.rank() != 0 && agreed.root_ok) PrintRankError("run", cluster, error);
    std::rethrow_exception(error);
  }
  if (!agreed.all_ok) throw InputError("the study cannot be read on every rank (see above)");

  // The study's `threads` 0: the node's hardware threads shared among its ranks.
  const int threads = options.threads > 0 ? options.threads
                      : spec->threads > 0  ? spec->threads
                                           : cluster.DefaultThreadsPerRank();
  MonteCarloOptions monte_carlo = spec->monte_carlo_options;
  if (monte_carlo.threads <= 0) monte_carlo.threads = threads;
  TaskFunction function =
      MakeStudyTaskFunction(std::make_shared<const StudyDesigns>(StudyDesigns::Of(*spec)), monte_carlo);
  if (cluster.rank() != 0) {
    ServeOrAbort("run", cluster, std::move(function), threads);
    return 0;
  }
  RunOptions run = MakeRunOptions(options);
  run.threads = threads;
  RunResult result;
  {
    const std::unique_ptr<TaskExecutor> executor = cluster.MakeExecutor(std::move(function), threads);
    run.executor = executor.get();
    result = RunStudy(*spec, run);
  }
  return Report(*spec, options, result);
}

}  // namespace

Command RegisterRunCommand(CLI::App& parent, const Cluster& cluster) {
  auto options = std::make_shared<RunCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "run",
      "Run a design study: a sweep, an optimization (Ipopt or NLopt) or a Pareto front over "
      "design fields named by JSON Pointer. Writes evaluations.csv, summary.json, CSV and PNG "
      "(or SVG) plots into the output directory, and resumes from its evaluation store. Under mpirun "
      "the evaluations are spread over the ranks (docs/parallel.md). Exit codes: 0 done; 2 bad "
      "input; 3 numerical failure; 4 installation error; 5 done, but no design met the "
      "constraints (best_design.json is the least infeasible, marked \"feasible\": false).");
  app->add_option("study", options->study_file, "study spec (JSON; see docs/studies.md)")
      ->required();
  app->add_option("-o,--out", options->out_dir,
                  "output directory (default results/<study name>/); holds the evaluation "
                  "store, so rerunning into the same directory resumes");
  app->add_option("--threads,--threads-per-rank", options->threads,
                  "parallel evaluations per rank (default: the study's `threads`; 0 there, the "
                  "default: all hardware threads, shared among the node's ranks)")
      ->check(CLI::Range(1, 256));
  app->add_flag("--no-plots", options->no_plots, "write CSV only, do not run gnuplot");
  app->add_flag("--no-report", options->no_report,
                "do not write report.html (the study in one self-contained page; `halfcar report "
                "DIR` writes it later)");
  app->add_option("--plot-format", options->plot_format,
                  "file format of the figures: png (the default) or svg (vector)")
      ->check(CLI::IsMember({"png", "svg"}));
  app->add_flag("-q,--quiet", options->quiet, "no progress lines on stderr");
  return {app,
          [options, &cluster]() {
            if (cluster.distributed()) return RunOnCluster(*options, cluster);
            const StudySpec spec = LoadStudySpec(options->study_file);
            return Report(spec, *options, RunStudy(spec, MakeRunOptions(*options)));
          },
          /*uses_all_ranks=*/true};
}

}  // namespace halfcar
