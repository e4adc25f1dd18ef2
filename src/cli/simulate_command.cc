// halfcar simulate SPEC [-o FILE] [--histories DIR] [--quiet]
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "report/documents.h"
#include "report/result_writer.h"
#include "report/simulation_report.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {
struct SimulateOptions {
  std::string spec_file;
  std::string output_file;
  std::string histories_dir;
  bool quiet = false;
};
}  // namespace

Command RegisterSimulateCommand(CLI::App& parent) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* app = parent.add_subcommand(
      "simulate",
      "Monte Carlo validation of a design: random roads by the spectral representation, the "
      "nonlinear Bouc-Wen half car integrated (RK4) under the preview LQR of the converged "
      "equivalent-linear model, pooled rms with standard errors and 95% intervals next to "
      "the equivalent-linear and band-limited linear values. Writes JSON.");
  app->add_option("spec", options->spec_file,
                  "design spec with an optional monte_carlo block (JSON; see docs/simulation.md)")
      ->required();
  app->add_option("-o,--output", options->output_file,
                  "write the result here instead of stdout (written atomically)");
  app->add_option("--histories", options->histories_dir,
                  "write first_realization.csv and road_psd.csv into this directory");
  app->add_flag("--quiet", options->quiet, "no progress on stderr");
  return {app, [options]() {
            const nlohmann::json spec = ReadJsonFile(options->spec_file);
            const std::string base =
                std::filesystem::path(options->spec_file).parent_path().string();
            const SimulationSpec parsed = ReadSimulationSpec(spec, base);
            const double duration = parsed.monte_carlo.duration;
            const bool show = !options->quiet && isatty(fileno(stderr));
            bool shown = false;
            auto progress = [&](const MonteCarloProgress& p) {
              if (!show || p.elapsed < 1.0) return;
              const double rate = p.done * duration / p.elapsed;
              const double eta = p.done > 0 ? p.elapsed * (p.total - p.done) / p.done : 0.0;
              std::fprintf(stderr, "\rsimulate: %d/%d realizations, %.0f simulated s per s, ETA %.0f s   ",
                           p.done, p.total, rate, eta);
              shown = true;
            };
            const bool histories = !options->histories_dir.empty();
            const SimulationRun run = SimulateDocument(parsed, spec, histories, progress);
            if (shown) std::fprintf(stderr, "\n");
            if (histories) {
              WriteHistories(options->histories_dir, parsed.design.design, parsed.monte_carlo,
                             *run.first);
            }
            WriteJsonResult(run.document, options->output_file);
            return 0;
          }};
}

}  // namespace halfcar
