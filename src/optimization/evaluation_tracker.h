#pragma once
// What every optimizer backend shares: turning metrics into the scaled objective and
// inequalities it minimizes, and the bookkeeping of one run (evaluation count, failures,
// best feasible design, budget, progress).
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optimization/optimizer.h"
#include "optimization/problem.h"

namespace halfcar::internal {

// c = sign * (metric - bound) / scale <= 0: `min <= metric` has sign -1, `metric <= max` +1.
struct ScaledInequality {
  int metric = 0;
  double bound = 0;
  double sign = 1;
  double scale = 1;
};

std::vector<ScaledInequality> MakeInequalities(const Problem& problem);

// max(0, max_i c_i): 0 for a feasible design.
double MaxViolation(const std::vector<ScaledInequality>& inequalities,
                    const Eigen::VectorXd& metrics);

// Objective k in the minimize sense (sign-flipped if maximized), and all of them.
double MinimizeSenseObjective(const Problem& problem, int k, const Eigen::VectorXd& metrics);
Eigen::VectorXd MinimizeSenseObjectives(const Problem& problem, const Eigen::VectorXd& metrics);

// problem.evaluate made total: an exception, a wrong metric count or a non-finite objective
// or constrained metric becomes a failed ProblemEvaluation with its reason.
ProblemEvaluation SafeEvaluate(const Problem& problem, const Eigen::VectorXd& x);
// The checks of SafeEvaluate on an evaluation already made.
ProblemEvaluation CheckedEvaluation(const Problem& problem, ProblemEvaluation evaluation);

// The scaled objective value returned for a failed design by backends that cannot be told
// about failures (NLopt, pagmo): well above anything seen so far, but finite.
double FailedObjectiveValue(double largest_magnitude_seen);

// Bookkeeping of one optimizer run over objective 0 of `problem`. Thread-safe.
class EvaluationTracker {
 public:
  // `budget`: evaluations allowed in this run; `evaluation_offset` is added to the counts
  // handed to `progress` (for multi-start and Pareto sweeps).
  EvaluationTracker(const Problem& problem, const OptimizerOptions& options, int budget,
                    int evaluation_offset, ProgressCallback progress);

  // Evaluates the design at unit point u (clamped into the box).
  ProblemEvaluation EvaluateUnit(const Eigen::VectorXd& u);

  // The problem with its evaluate routed through this tracker, for gradient providers.
  const Problem& counted_problem() const { return counted_problem_; }

  // Scaled objective (divided by |objective| at the first successful design) and
  // inequality values of an ok evaluation.
  double ScaledObjective(const ProblemEvaluation& evaluation);
  Eigen::VectorXd ScaledInequalities(const ProblemEvaluation& evaluation) const;
  // d(scaled objective)/du and d(scaled inequalities)/du from the metrics' Jacobian.
  Eigen::VectorXd ObjectiveGradient(const Eigen::MatrixXd& metric_jacobian);
  Eigen::MatrixXd InequalityJacobian(const Eigen::MatrixXd& metric_jacobian) const;

  int inequality_count() const { return static_cast<int>(inequalities_.size()); }
  bool BudgetExhausted() const;
  bool TimeExhausted() const;
  // Largest |scaled objective| seen, for FailedObjectiveValue.
  double largest_objective_magnitude() const;

  // Every objective in the minimize sense, for a backend that knows neither constraints nor
  // failed designs (pagmo's NSGA-II ranks by domination alone): a feasible design keeps its
  // values, an infeasible one takes kInfeasibleObjective (1 + violation) in each, a failed one
  // kFailedObjective, so that any feasible design dominates any infeasible one, less violation
  // dominates more, and every design dominates a failed one (objectives are physical
  // quantities far below these values).
  Eigen::VectorXd UnconstrainedObjectives(const ProblemEvaluation& evaluation) const;
  bool IsFeasible(const ProblemEvaluation& evaluation) const;
  static constexpr double kInfeasibleObjective = 1e20;
  static constexpr double kFailedObjective = 1e30;

  // Fills the counts, best design, history and wall time of `result` (not the status).
  void FillResult(OptimizationResult& result) const;
  bool found_feasible() const;

 private:
  ProblemEvaluation Record(const Eigen::VectorXd& x, ProblemEvaluation evaluation);
  double ObjectiveScale();

  const Problem& problem_;
  Problem counted_problem_;
  std::vector<ScaledInequality> inequalities_;
  double constraint_tolerance_;
  int budget_;
  int evaluation_offset_;
  double max_time_;
  ProgressCallback progress_;
  std::chrono::steady_clock::time_point start_time_;

  std::atomic<int> reserved_{0};  // evaluations started, refused ones included
  mutable std::mutex mutex_;
  int evaluations_ = 0;
  int failed_ = 0;
  std::string first_failure_;
  double objective_scale_ = 0;  // 0 until the first successful design
  double largest_magnitude_ = 1;
  bool have_feasible_ = false;
  double best_objective_ = 0;   // minimize sense
  Eigen::VectorXd best_x_;
  ProblemEvaluation best_;
  bool have_any_ok_ = false;
  double least_violation_ = 0;
  Eigen::VectorXd least_violation_x_;
  ProblemEvaluation least_violation_evaluation_;
  std::vector<double> history_;
};

}  // namespace halfcar::internal

namespace halfcar::internal {

// How one backend run ended, in the backend's own terms.
struct RunStatus {
  bool converged = false;   // the backend's success (see docs/optimization.md)
  std::string termination;  // e.g. "Solve_Succeeded", "XTOL_REACHED"
  std::string message;
};

// The point last evaluated and the Jacobian last computed, so that a backend asking for
// objective and constraints (and their derivatives) at the same u evaluates once.
class PointCache {
 public:
  PointCache(EvaluationTracker& tracker, GradientProvider& gradient)
      : tracker_(tracker), gradient_(gradient) {}
  const ProblemEvaluation& At(const Eigen::VectorXd& u);
  // Metrics' Jacobian at u; nullptr if the design or a needed neighbour failed.
  const Eigen::MatrixXd* JacobianAt(const Eigen::VectorXd& u);

 private:
  EvaluationTracker& tracker_;
  GradientProvider& gradient_;
  Eigen::VectorXd u_, jacobian_u_;
  ProblemEvaluation evaluation_;
  Eigen::MatrixXd jacobian_;
  bool jacobian_ok_ = false;
};

}  // namespace halfcar::internal
