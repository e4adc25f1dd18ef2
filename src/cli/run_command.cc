// halfcar run STUDY [--out DIR]
#include <iostream>

#include "cli/command.h"
#include "study/study_runner.h"

namespace halfcar {

namespace {
struct RunCommandOptions {
  std::string study_file;
  std::string out_dir;
  bool no_plots = false;
  bool quiet = false;
  int threads = 0;
};
}  // namespace

Command RegisterRunCommand(CLI::App& parent) {
  auto options = std::make_shared<RunCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "run",
      "Run a design study: a sweep, an optimization (Ipopt or NLopt) or a Pareto front over "
      "design fields named by JSON Pointer. Writes evaluations.csv, summary.json, CSV and PNG "
      "plots into the output directory, and resumes from its evaluation store.");
  app->add_option("study", options->study_file, "study spec (JSON; see docs/studies.md)")
      ->required();
  app->add_option("-o,--out", options->out_dir,
                  "output directory (default results/<study name>/); holds the evaluation "
                  "store, so rerunning into the same directory resumes");
  app->add_option("--threads", options->threads,
                  "parallel evaluations in sweeps (default: the study's `threads`, 2)")
      ->check(CLI::Range(1, 256));
  app->add_flag("--no-plots", options->no_plots, "write CSV only, do not run gnuplot");
  app->add_flag("-q,--quiet", options->quiet, "no progress lines on stderr");
  return {app, [options]() {
            const StudySpec spec = LoadStudySpec(options->study_file);
            RunOptions run;
            run.out_dir = options->out_dir;
            run.plots = !options->no_plots;
            run.progress = !options->quiet;
            run.threads = options->threads;
            const RunResult r = RunStudy(spec, run);
            for (const auto& w : r.warnings) std::cerr << "halfcar run: warning: " << w << "\n";
            const std::string dir =
                options->out_dir.empty() ? DefaultOutputDirectory(spec) : options->out_dir;
            std::cout << "halfcar run: " << spec.name << ": " << r.evaluations
                      << " evaluations (" << r.computed << " computed, " << r.from_store
                      << " from the store, " << r.repeated << " repeated, " << r.failed
                      << " failed) in "
                      << r.summary.value("wall_time", 0.0) << " s; results in " << dir << "\n";
            return 0;
          }};
}

}  // namespace halfcar
