// halfcar simulate SPEC [-o FILE] [--histories DIR] [--quiet]; under mpirun the realizations
// are spread over the job's ranks.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>

#include "base/errors.h"
#include "cli/command.h"
#include "report/documents.h"
#include "report/result_writer.h"
#include "report/simulation_report.h"
#include "simulation/band_limited_response.h"
#include "simulation/design_simulation.h"
#include "spec/design_spec.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {
struct SimulateOptions {
  std::string spec_file;
  std::string output_file;
  std::string histories_dir;
  bool quiet = false;
  int threads = 0;
};

struct SimulateInput {
  nlohmann::json spec;
  DesignSpec design;
  MonteCarloOptions monte_carlo;
};

SimulateInput ReadInput(const SimulateOptions& options) {
  SimulateInput in;
  in.spec = ReadJsonFile(options.spec_file);
  const std::string base = std::filesystem::path(options.spec_file).parent_path().string();
  SimulationSpec parsed = ReadSimulationSpec(in.spec, base);
  in.spec = InlineFittedSprings(in.spec, base);  // the echo records the spring values used
  in.design = std::move(parsed.design);
  in.monte_carlo = parsed.monte_carlo;
  if (options.threads > 0) in.monte_carlo.threads = options.threads;
  if (const std::string problem = in.monte_carlo.HistoryLimitProblem();
      !options.histories_dir.empty() && !problem.empty()) {
    throw InputError("--histories: " + problem);
  }
  return in;
}

// Writes the histories and the result document. `parallel`: ranks and threads per rank.
int Finish(const SimulateOptions& options, const SimulateInput& in,
           const DesignSimulation& simulation, const FirstRealization& first, int ranks) {
  if (!options.histories_dir.empty()) {
    WriteHistories(options.histories_dir, in.design.design, in.monte_carlo, first);
  }
  nlohmann::json result = SimulationToJson(in.design.design, in.monte_carlo, simulation, in.spec);
  // How the run was spread (like the wall time, not part of the results).
  result["parallel"] = {{"ranks", ranks}, {"threads_per_rank", simulation.monte_carlo.threads}};
  WriteJsonResult(result, options.output_file);
  // The warnings (the deviation's among them when outputs are beyond it), else the one line
  // that says how close the simulation came to the linear reference.
  for (const auto& w : result["warnings"]) {
    std::cerr << "halfcar simulate: warning: " << w.get<std::string>() << "\n";
  }
  if (!result["deviation"]["beyond"].empty() || options.quiet) return 0;
  std::cerr << "halfcar simulate: " << result["deviation"]["summary"].get<std::string>() << "\n";
  return 0;
}

// Progress on stderr (a terminal only): realizations, simulated seconds per second, ETA.
class ProgressLine {
 public:
  ProgressLine(const SimulateOptions& options, double duration)
      : show_(!options.quiet && isatty(fileno(stderr))), duration_(duration) {}
  MonteCarloProgressCallback Callback() {
    return [this](const MonteCarloProgress& p) {
      if (!show_ || p.elapsed < 1.0) return;
      const double rate = p.done * duration_ / p.elapsed;
      const double eta = p.done > 0 ? p.elapsed * (p.total - p.done) / p.done : 0.0;
      std::fprintf(stderr, "\rsimulate: %d/%d realizations, %.0f simulated s per s, ETA %.0f s   ",
                   p.done, p.total, rate, eta);
      shown_ = true;
    };
  }
  ~ProgressLine() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  bool show_;
  double duration_;
  bool shown_ = false;
};

int SimulateHere(const SimulateOptions& options) {
  const SimulateInput in = ReadInput(options);
  FirstRealization first;
  const bool histories = !options.histories_dir.empty();
  DesignSimulation simulation;
  {
    ProgressLine line(options, in.monte_carlo.duration);
    simulation = SimulateDesign(in.design.design, in.design.linearization, in.monte_carlo,
                                line.Callback(), histories ? &first : nullptr);
  }
  return Finish(options, in, simulation, first, 1);
}

// Every rank reads the spec and solves the equivalent-linear fixed point (the realizations'
// gains; the same numbers on every rank); rank 0 pools the realizations all ranks simulate.
int SimulateOnCluster(const SimulateOptions& options, const Cluster& cluster) {
  std::optional<SimulateInput> in;
  DesignSimulation simulation;
  std::exception_ptr error;
  try {
    in = ReadInput(options);
    if (in->monte_carlo.threads <= 0) in->monte_carlo.threads = cluster.DefaultThreadsPerRank();
    simulation.linear = EvaluateDesign(in->design.design, in->design.linearization);
  } catch (...) {
    error = std::current_exception();
  }
  const ClusterAgreement agreed = cluster.Agree(!error);
  if (error) {
    if (cluster.rank() != 0 && agreed.root_ok) PrintRankError("simulate", cluster, error);
    std::rethrow_exception(error);
  }
  if (!agreed.all_ok) throw InputError("the spec cannot be read on every rank (see above)");

  const Design& design = in->design.design;
  const MonteCarloOptions& mc = in->monte_carlo;
  TaskFunction function = MakeRealizationTaskFunction(design, simulation.linear.solution, mc);
  if (cluster.rank() != 0) {
    ServeOrAbort("simulate", cluster, std::move(function), mc.threads);
    return 0;
  }
  simulation.band_limited =
      BandLimitedHalfCarResponse(design.vehicle, simulation.linear.solution.model,
                                 simulation.linear.solution.gains,
                                 design.control, design.road,
                                 2.0 * M_PI * mc.road.cutoff_frequency,
                                 &simulation.band_limited_weighted);
  FirstRealization first;
  const bool histories = !options.histories_dir.empty();
  {
    const std::unique_ptr<TaskExecutor> executor = cluster.MakeExecutor(std::move(function), mc.threads);
    ProgressLine line(options, mc.duration);
    simulation.monte_carlo = RunMonteCarlo(design, simulation.linear.solution, mc, *executor,
                                           line.Callback(), histories ? &first : nullptr);
  }
  return Finish(options, *in, simulation, first, cluster.size());
}

}  // namespace

Command RegisterSimulateCommand(CLI::App& parent, const Cluster& cluster) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* app = parent.add_subcommand(
      "simulate",
      "Monte Carlo validation of a design: random roads by the spectral representation, the "
      "nonlinear Bouc-Wen half car integrated (RK4) under the preview LQR of the converged "
      "equivalent-linear model, pooled rms with standard errors and 95% intervals next to "
      "the equivalent-linear and band-limited linear values, and their deviation from the "
      "band-limited linear values (in percent and in standard errors; one line on stderr, a "
      "warning naming the outputs beyond 3 standard errors and 5 %). Writes JSON. Under "
      "mpirun the realizations are spread over the ranks (docs/parallel.md).");
  app->add_option("spec", options->spec_file,
                  "design spec with an optional monte_carlo block (JSON; see docs/simulation.md)")
      ->required();
  app->add_option("-o,--output", options->output_file,
                  "write the result here instead of stdout (written atomically)");
  app->add_option("--histories", options->histories_dir,
                  "write first_realization.csv and road_psd.csv into this directory");
  app->add_option("--threads,--threads-per-rank", options->threads,
                  "realizations simulated at once per rank (default: the monte_carlo block's "
                  "`threads`; 0 there: the node's hardware threads shared among its ranks)")
      ->check(CLI::Range(1, 1024));
  app->add_flag("--quiet", options->quiet,
                "no progress and no deviation summary on stderr (warnings still)");
  return {app,
          [options, &cluster]() {
            return cluster.distributed() ? SimulateOnCluster(*options, cluster)
                                         : SimulateHere(*options);
          },
          /*uses_all_ranks=*/true};
}

}  // namespace halfcar
