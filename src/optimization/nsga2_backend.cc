#include "optimization/nsga2_backend.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "optimization/evaluation_tracker.h"

namespace halfcar::internal {
namespace {

// pagmo's view of the problem: unit box, objectives in minimize sense. Infeasible designs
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

struct Nsga2Problem {
  std::shared_ptr<Nsga2Context> context;

  pagmo::vector_double fitness(const pagmo::vector_double& decision) const {
    const Problem& problem = *context->problem;
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(decision.data(),
                                                                decision.size());
    const ProblemEvaluation evaluation = SafeEvaluate(problem, FromUnit(problem, u));
    const size_t count = problem.objectives.size();
    pagmo::vector_double values(count, 1e30);
    bool feasible = false;
    if (evaluation.ok) {
      const double violation = MaxViolation(context->inequalities, evaluation.metrics);
      feasible = violation <= context->constraint_tolerance;
      const Eigen::VectorXd objectives = MinimizeSenseObjectives(problem, evaluation.metrics);
      for (size_t k = 0; k < count; ++k) {
        values[k] = feasible ? objectives[k] : 1e20 * (1 + violation);
      }
    }
    std::lock_guard<std::mutex> lock(context->mutex);
    ++context->evaluations;
    if (!evaluation.ok) ++context->failed;
    if (feasible && !(values[0] >= context->best_first)) context->best_first = values[0];
    context->evaluated[decision] = evaluation;
    if (context->progress) {
      const double best = problem.objectives[0].maximize ? -context->best_first
                                                         : context->best_first;
      context->progress(context->evaluations, best, !std::isnan(best));
    }
    return values;
  }

  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const size_t n = context->problem->variables.size();
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }

  pagmo::vector_double::size_type get_nobj() const { return context->problem->objectives.size(); }
  std::string get_name() const { return "halfcar design problem"; }
};

}  // namespace

Nsga2Outcome RunNsga2(const Problem& problem, const ParetoOptions& options,
                      ProgressCallback progress) {
  auto context = std::make_shared<Nsga2Context>();
  context->problem = &problem;
  context->inequalities = MakeInequalities(problem);
  context->constraint_tolerance = options.optimizer.constraint_tolerance;
  context->progress = std::move(progress);
  // pagmo's NSGA-II needs a population that is a multiple of 4 and at least 8.
  const int population_size = std::max(8, (options.points + 3) / 4 * 4);
  pagmo::problem udp{Nsga2Problem{context}};
  pagmo::population population(udp, static_cast<pagmo::population::size_type>(population_size),
                               options.seed);
  pagmo::algorithm algorithm{pagmo::nsga2(static_cast<unsigned>(options.generations), 0.95, 10.,
                                          0.01, 50., options.seed)};
  population = algorithm.evolve(population);
  Nsga2Outcome outcome;
  for (const pagmo::vector_double& decision : population.get_x()) {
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
