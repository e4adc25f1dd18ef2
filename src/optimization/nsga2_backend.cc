#include "optimization/nsga2_backend.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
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

  // The objective values pagmo minimizes for one decision vector and its evaluation.
  pagmo::vector_double Fitness(const pagmo::vector_double& decision,
                               const ProblemEvaluation& evaluation) const {
    const Problem& problem = *context->problem;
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

  pagmo::vector_double fitness(const pagmo::vector_double& decision) const {
    const Problem& problem = *context->problem;
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(decision.data(),
                                                                decision.size());
    return Fitness(decision, SafeEvaluate(problem, FromUnit(problem, u)));
  }

  // A whole population (the initial one, each generation's offspring) as one batch: spread
  // over threads or ranks by EvaluateBatch, taken in population order.
  pagmo::vector_double batch_fitness(const pagmo::vector_double& decisions) const {
    const Problem& problem = *context->problem;
    const size_t n = problem.variables.size();
    const size_t count = n == 0 ? 0 : decisions.size() / n;
    std::vector<Eigen::VectorXd> xs;
    xs.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      xs.push_back(FromUnit(problem, Eigen::Map<const Eigen::VectorXd>(
                                         decisions.data() + i * n, static_cast<Eigen::Index>(n))));
    }
    const std::vector<ProblemEvaluation> results = EvaluateBatch(problem, xs);
    pagmo::vector_double fitnesses;
    fitnesses.reserve(count * problem.objectives.size());
    for (size_t i = 0; i < count; ++i) {
      const pagmo::vector_double decision(decisions.begin() + static_cast<long>(i * n),
                                          decisions.begin() + static_cast<long>((i + 1) * n));
      const pagmo::vector_double f = Fitness(decision, CheckedEvaluation(problem, results[i]));
      fitnesses.insert(fitnesses.end(), f.begin(), f.end());
    }
    return fitnesses;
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
  // The initial population and every generation's offspring are evaluated as batches.
  const pagmo::bfe batch{pagmo::member_bfe{}};
  pagmo::population population(udp, batch,
                               static_cast<pagmo::population::size_type>(population_size),
                               options.seed);
  pagmo::nsga2 nsga2(static_cast<unsigned>(options.generations), 0.95, 10., 0.01, 50.,
                     options.seed);
  nsga2.set_bfe(batch);
  pagmo::algorithm algorithm{nsga2};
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
