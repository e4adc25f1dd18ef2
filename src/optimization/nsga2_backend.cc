#include "optimization/nsga2_backend.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/plugin_loader.h"
#include "optimization/evaluation_tracker.h"
#include "optimization/nsga2_plugin_abi.h"

namespace halfcar::internal {
namespace {

// The problem as the plugin sees it: unit box, objectives in minimize sense. Infeasible designs
// get every objective 1e20 (1 + violation) and failed ones 1e30, so that any feasible design
// dominates them and less violation dominates more (pagmo's NSGA-II has no constraints).
struct Nsga2Context {
  const Problem* problem = nullptr;
  std::vector<ScaledInequality> inequalities;
  double constraint_tolerance = 0;
  ProgressCallback progress;
  std::mutex mutex;
  std::map<std::vector<double>, ProblemEvaluation> evaluated;
  int evaluations = 0, failed = 0;
  double best_first = NAN;
};

// The objective values the plugin minimizes for one decision vector and its evaluation.
std::vector<double> Fitness(Nsga2Context& context, const std::vector<double>& decision,
                            const ProblemEvaluation& evaluation) {
  const Problem& problem = *context.problem;
  const size_t count = problem.objectives.size();
  std::vector<double> values(count, 1e30);
  bool feasible = false;
  if (evaluation.ok) {
    const double violation = MaxViolation(context.inequalities, evaluation.metrics);
    feasible = violation <= context.constraint_tolerance;
    const Eigen::VectorXd objectives = MinimizeSenseObjectives(problem, evaluation.metrics);
    for (size_t k = 0; k < count; ++k) {
      values[k] = feasible ? objectives[k] : 1e20 * (1 + violation);
    }
  }
  std::lock_guard<std::mutex> lock(context.mutex);
  ++context.evaluations;
  if (!evaluation.ok) ++context.failed;
  if (feasible && !(values[0] >= context.best_first)) context.best_first = values[0];
  context.evaluated[decision] = evaluation;
  if (context.progress) {
    const double best = problem.objectives[0].maximize ? -context.best_first
                                                       : context.best_first;
    context.progress(context.evaluations, best, !std::isnan(best));
  }
  return values;
}

// HalfcarNsga2Request::batch_objectives: a whole population (the initial one, each
// generation's offspring) as one batch, spread over threads or ranks by EvaluateBatch and
// taken in population order. An exception stays with the host (Nsga2Host::error).
struct Nsga2Host {
  Nsga2Context* context = nullptr;
  std::exception_ptr error;
};

int BatchObjectives(void* opaque, const double* decisions, size_t count, double* values) {
  Nsga2Host& host = *static_cast<Nsga2Host*>(opaque);
  try {
    const Problem& problem = *host.context->problem;
    const size_t n = problem.variables.size();
    std::vector<Eigen::VectorXd> xs;
    xs.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      xs.push_back(FromUnit(problem, Eigen::Map<const Eigen::VectorXd>(
                                         decisions + i * n, static_cast<Eigen::Index>(n))));
    }
    const std::vector<ProblemEvaluation> results = EvaluateBatch(problem, xs);
    for (size_t i = 0; i < count; ++i) {
      const std::vector<double> decision(decisions + i * n, decisions + (i + 1) * n);
      const std::vector<double> f =
          Fitness(*host.context, decision, CheckedEvaluation(problem, results[i]));
      std::copy(f.begin(), f.end(), values + i * f.size());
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
  auto context = std::make_shared<Nsga2Context>();
  context->problem = &problem;
  context->inequalities = MakeInequalities(problem);
  context->constraint_tolerance = options.optimizer.constraint_tolerance;
  context->progress = std::move(progress);
  const Plugin& plugin = LoadedPlugin();
  // pagmo's NSGA-II needs a population that is a multiple of 4 and at least 8.
  const int population_size = std::max(8, (options.points + 3) / 4 * 4);
  Nsga2Host host{context.get(), nullptr};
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
    const auto it = context->evaluated.find(decision);
    if (it == context->evaluated.end() || !it->second.ok) continue;
    if (MaxViolation(context->inequalities, it->second.metrics) >
        context->constraint_tolerance) {
      continue;
    }
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(decision.data(), decision.size());
    outcome.feasible.push_back(DesignPoint{FromUnit(problem, u), it->second});
  }
  outcome.evaluations = context->evaluations;
  outcome.failed = context->failed;
  return outcome;
}

}  // namespace halfcar::internal
