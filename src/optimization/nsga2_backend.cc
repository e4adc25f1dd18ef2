#include "optimization/nsga2_backend.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/plugin_loader.h"
#include "optimization/evaluation_tracker.h"
#include "optimization/nsga2_plugin_abi.h"

namespace halfcar::internal {
namespace {

// HalfcarNsga2Request::batch_objectives: a whole population (the initial one, each
// generation's offspring) as one batch through the run's tracker (spread over threads or
// ranks by the problem's evaluate_batch, recorded in population order), answered with the
// tracker's unconstrained objectives. An exception stays with the host (error).
struct Nsga2Host {
  EvaluationTracker* tracker = nullptr;
  const Problem* problem = nullptr;
  std::map<std::vector<double>, ProblemEvaluation> evaluated;  // by decision vector
  std::exception_ptr error;
};

int BatchObjectives(void* opaque, const double* decisions, size_t count, double* values) {
  Nsga2Host& host = *static_cast<Nsga2Host*>(opaque);
  try {
    const Problem& problem = *host.problem;
    const size_t n = problem.variables.size();
    std::vector<Eigen::VectorXd> xs;
    xs.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      xs.push_back(FromUnit(problem, Eigen::Map<const Eigen::VectorXd>(
                                         decisions + i * n, static_cast<Eigen::Index>(n))));
    }
    const std::vector<ProblemEvaluation> results =
        EvaluateBatch(host.tracker->counted_problem(), xs);
    const size_t k = problem.objectives.size();
    for (size_t i = 0; i < count; ++i) {
      const Eigen::VectorXd f = host.tracker->UnconstrainedObjectives(results[i]);
      std::copy(f.data(), f.data() + k, values + i * k);
      host.evaluated[std::vector<double>(decisions + i * n, decisions + (i + 1) * n)] = results[i];
    }
    return 0;
  } catch (...) {
    host.error = std::current_exception();
    return 1;
  }
}

// The plugin's entry point, loaded once per process and kept (pagmo's thread pools outlive
// any one run); base/plugin_loader.h says where it is looked for.
struct Plugin {
  HalfcarNsga2EvolveFunction evolve = nullptr;
  std::string error;  // why there is none
};

Plugin LoadNsga2Plugin() {
  const OpenedPlugin loaded = OpenPlugin("halfcar_nsga2.so", "the NSGA-II plugin",
                                         "halfcar_nsga2_abi", HALFCAR_NSGA2_ABI,
                                         {"halfcar_nsga2_evolve"});
  return {reinterpret_cast<HalfcarNsga2EvolveFunction>(loaded.Symbol("halfcar_nsga2_evolve")),
          loaded.error};
}

const Plugin& LoadedPlugin() {
  static const Plugin plugin = LoadNsga2Plugin();  // thread-safe, once per process
  if (plugin.evolve == nullptr) throw InstallationError(plugin.error);
  return plugin;
}

}  // namespace

void RequireNsga2Plugin() { LoadedPlugin(); }

Nsga2Outcome RunNsga2(const Problem& problem, const ParetoOptions& options,
                      ProgressCallback progress) {
  const Plugin& plugin = LoadedPlugin();
  // pagmo's NSGA-II needs a population that is a multiple of 4 and at least 8.
  const int population_size = std::max(8, (options.points + 3) / 4 * 4);
  // The budget NSGA-II spends: the first population and each generation's offspring.
  const int budget = population_size * (options.generations + 1);
  EvaluationTracker tracker(problem, options.optimizer, budget, 0, std::move(progress));
  Nsga2Host host{&tracker, &problem, {}, nullptr};
  HalfcarNsga2Request request{};
  request.variables = static_cast<int>(problem.variables.size());
  request.objectives = static_cast<int>(problem.objectives.size());
  request.population = population_size;
  request.generations = options.generations;
  request.seed = static_cast<unsigned>(options.seed);
  // pagmo's defaults: SBX crossover 0.95 with distribution index 10, polynomial mutation
  // 0.01 with index 50.
  request.crossover_probability = 0.95;
  request.crossover_distribution = 10.;
  request.mutation_probability = 0.01;
  request.mutation_distribution = 50.;
  request.host = &host;
  request.batch_objectives = &BatchObjectives;
  std::vector<double> final_decisions(static_cast<size_t>(population_size) *
                                      problem.variables.size());
  char error[512] = "";
  const int status = plugin.evolve(&request, final_decisions.data(), error, sizeof error);
  if (host.error) std::rethrow_exception(host.error);
  if (status != 0) throw std::runtime_error(std::string("NSGA-II (pagmo2): ") + error);
  Nsga2Outcome outcome;
  const size_t n = problem.variables.size();
  for (int i = 0; i < population_size; ++i) {
    const std::vector<double> decision(final_decisions.begin() + static_cast<long>(i * n),
                                       final_decisions.begin() + static_cast<long>((i + 1) * n));
    const auto it = host.evaluated.find(decision);
    if (it == host.evaluated.end() || !tracker.IsFeasible(it->second)) continue;
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(decision.data(), decision.size());
    outcome.feasible.push_back(DesignPoint{FromUnit(problem, u), it->second});
  }
  OptimizationResult counts;
  tracker.FillResult(counts);
  outcome.evaluations = counts.evaluations;
  outcome.failed = counts.failed_evaluations;
  return outcome;
}

}  // namespace halfcar::internal
