#include "optimization/evaluation_tracker.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

namespace halfcar::internal {

std::vector<ScaledInequality> MakeInequalities(const Problem& problem) {
  std::vector<ScaledInequality> inequalities;
  for (const Constraint& c : problem.constraints) {
    auto scale_for = [&](double bound) {
      if (c.scale) return *c.scale;
      return std::abs(bound) > 0 ? std::abs(bound) : 1.0;
    };
    if (c.min) inequalities.push_back({c.metric, *c.min, -1.0, scale_for(*c.min)});
    if (c.max) inequalities.push_back({c.metric, *c.max, 1.0, scale_for(*c.max)});
  }
  return inequalities;
}

double MaxViolation(const std::vector<ScaledInequality>& inequalities,
                    const Eigen::VectorXd& metrics) {
  double violation = 0;
  for (const ScaledInequality& c : inequalities) {
    violation = std::max(violation, c.sign * (metrics[c.metric] - c.bound) / c.scale);
  }
  return violation;
}

double MinimizeSenseObjective(const Problem& problem, int k, const Eigen::VectorXd& metrics) {
  const Objective& objective = problem.objectives[k];
  return objective.maximize ? -metrics[objective.metric] : metrics[objective.metric];
}

Eigen::VectorXd MinimizeSenseObjectives(const Problem& problem, const Eigen::VectorXd& metrics) {
  Eigen::VectorXd values(problem.objectives.size());
  for (size_t k = 0; k < problem.objectives.size(); ++k) {
    values[k] = MinimizeSenseObjective(problem, static_cast<int>(k), metrics);
  }
  return values;
}

ProblemEvaluation SafeEvaluate(const Problem& problem, const Eigen::VectorXd& x) {
  const auto start = std::chrono::steady_clock::now();
  ProblemEvaluation evaluation;
  try {
    evaluation = problem.evaluate(x);
  } catch (const std::exception& error) {
    evaluation = ProblemEvaluation{};
    evaluation.reason = error.what();
  } catch (...) {
    evaluation = ProblemEvaluation{};
    evaluation.reason = "unknown exception";
  }
  if (evaluation.wall_time == 0) {
    evaluation.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return CheckedEvaluation(problem, std::move(evaluation));
}

ProblemEvaluation CheckedEvaluation(const Problem& problem, ProblemEvaluation evaluation) {
  if (!evaluation.ok) {
    if (evaluation.reason.empty()) evaluation.reason = "evaluation failed";
    return evaluation;
  }
  const auto expected = static_cast<Eigen::Index>(problem.metric_names.size());
  if (evaluation.metrics.size() != expected) {
    std::ostringstream reason;
    reason << "evaluate returned " << evaluation.metrics.size() << " metrics, expected "
           << expected;
    evaluation.ok = false;
    evaluation.reason = reason.str();
    return evaluation;
  }
  auto check = [&](int metric) {
    if (evaluation.ok && !std::isfinite(evaluation.metrics[metric])) {
      evaluation.ok = false;
      evaluation.reason = "metric " + problem.metric_names[metric] + " is not finite";
    }
  };
  for (const Objective& o : problem.objectives) check(o.metric);
  for (const Constraint& c : problem.constraints) check(c.metric);
  return evaluation;
}

double FailedObjectiveValue(double largest_magnitude_seen) {
  return 1 + 2 * largest_magnitude_seen;
}

EvaluationTracker::EvaluationTracker(const Problem& problem, const OptimizerOptions& options,
                                     int budget, int evaluation_offset,
                                     ProgressCallback progress)
    : problem_(problem),
      counted_problem_(problem),
      inequalities_(MakeInequalities(problem)),
      constraint_tolerance_(options.constraint_tolerance),
      budget_(budget),
      evaluation_offset_(evaluation_offset),
      max_time_(options.max_time),
      progress_(std::move(progress)),
      start_time_(std::chrono::steady_clock::now()) {
  // The budget is a hard cap: past it a design is refused (not evaluated, not counted), so
  // the backend stops on its own or through BudgetExhausted().
  counted_problem_.evaluate = [this](const Eigen::VectorXd& x) {
    if (reserved_++ >= budget_) {
      ProblemEvaluation refused;
      refused.reason = "evaluation budget spent";
      return refused;
    }
    return Record(x, SafeEvaluate(problem_, x));
  };
  // A batch (the points of a finite-difference gradient) is evaluated together but recorded
  // in the order of its points, so that counts, best design and history do not depend on
  // which evaluation finished first.
  counted_problem_.evaluate_batch = [this](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Eigen::VectorXd> allowed;
    for (const Eigen::VectorXd& x : xs) {
      if (reserved_++ >= budget_) break;
      allowed.push_back(x);
    }
    std::vector<ProblemEvaluation> results = EvaluateBatch(problem_, allowed);
    for (size_t i = 0; i < results.size(); ++i) {
      results[i] = Record(allowed[i], CheckedEvaluation(problem_, std::move(results[i])));
    }
    ProblemEvaluation refused;
    refused.reason = "evaluation budget spent";
    results.resize(xs.size(), refused);
    return results;
  };
}

ProblemEvaluation EvaluationTracker::EvaluateUnit(const Eigen::VectorXd& u) {
  const Eigen::VectorXd clamped = u.cwiseMax(0.0).cwiseMin(1.0);
  return counted_problem_.evaluate(FromUnit(problem_, clamped));
}

ProblemEvaluation EvaluationTracker::Record(const Eigen::VectorXd& x, ProblemEvaluation evaluation) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++evaluations_;
  if (!evaluation.ok) {
    ++failed_;
    if (first_failure_.empty()) first_failure_ = evaluation.reason;
  } else {
    const double objective = MinimizeSenseObjective(problem_, 0, evaluation.metrics);
    if (objective_scale_ == 0) {
      objective_scale_ = std::abs(objective) > 1e-300 ? std::abs(objective) : 1.0;
    }
    largest_magnitude_ = std::max(largest_magnitude_, std::abs(objective) / objective_scale_);
    const double violation = MaxViolation(inequalities_, evaluation.metrics);
    if (violation <= constraint_tolerance_) {
      if (!have_feasible_ || objective < best_objective_) {
        have_feasible_ = true;
        best_objective_ = objective;
        best_x_ = x;
        best_ = evaluation;
      }
    } else if (!have_any_ok_ || violation < least_violation_) {
      least_violation_ = violation;
      least_violation_x_ = x;
      least_violation_evaluation_ = evaluation;
    }
    have_any_ok_ = true;
  }
  const double best_metric =
      have_feasible_ ? (problem_.objectives[0].maximize ? -best_objective_ : best_objective_)
                     : std::numeric_limits<double>::quiet_NaN();
  history_.push_back(best_metric);
  if (progress_) progress_(evaluation_offset_ + evaluations_, best_metric, have_feasible_);
  return evaluation;
}

double EvaluationTracker::ObjectiveScale() {
  std::lock_guard<std::mutex> lock(mutex_);
  return objective_scale_ > 0 ? objective_scale_ : 1.0;
}

double EvaluationTracker::ScaledObjective(const ProblemEvaluation& evaluation) {
  return MinimizeSenseObjective(problem_, 0, evaluation.metrics) / ObjectiveScale();
}

Eigen::VectorXd EvaluationTracker::ScaledInequalities(const ProblemEvaluation& evaluation) const {
  Eigen::VectorXd values(inequalities_.size());
  for (size_t i = 0; i < inequalities_.size(); ++i) {
    const ScaledInequality& c = inequalities_[i];
    values[i] = c.sign * (evaluation.metrics[c.metric] - c.bound) / c.scale;
  }
  return values;
}

Eigen::VectorXd EvaluationTracker::ObjectiveGradient(const Eigen::MatrixXd& metric_jacobian) {
  const Objective& objective = problem_.objectives[0];
  const double sign = objective.maximize ? -1.0 : 1.0;
  return sign / ObjectiveScale() * metric_jacobian.row(objective.metric).transpose();
}

Eigen::MatrixXd EvaluationTracker::InequalityJacobian(
    const Eigen::MatrixXd& metric_jacobian) const {
  Eigen::MatrixXd jacobian(inequalities_.size(), metric_jacobian.cols());
  for (size_t i = 0; i < inequalities_.size(); ++i) {
    const ScaledInequality& c = inequalities_[i];
    jacobian.row(i) = c.sign / c.scale * metric_jacobian.row(c.metric);
  }
  return jacobian;
}

bool EvaluationTracker::BudgetExhausted() const { return reserved_ >= budget_; }

bool EvaluationTracker::TimeExhausted() const {
  if (max_time_ <= 0) return false;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_)
             .count() >= max_time_;
}

double EvaluationTracker::largest_objective_magnitude() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return largest_magnitude_;
}

Eigen::VectorXd EvaluationTracker::UnconstrainedObjectives(const ProblemEvaluation& e) const {
  const Eigen::Index k = static_cast<Eigen::Index>(problem_.objectives.size());
  if (!e.ok) return Eigen::VectorXd::Constant(k, kFailedObjective);
  const double violation = MaxViolation(inequalities_, e.metrics);
  if (violation <= constraint_tolerance_) return MinimizeSenseObjectives(problem_, e.metrics);
  return Eigen::VectorXd::Constant(k, kInfeasibleObjective * (1 + violation));
}

bool EvaluationTracker::IsFeasible(const ProblemEvaluation& e) const {
  return e.ok && MaxViolation(inequalities_, e.metrics) <= constraint_tolerance_;
}

bool EvaluationTracker::found_feasible() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return have_feasible_;
}

void EvaluationTracker::FillResult(OptimizationResult& result) const {
  std::lock_guard<std::mutex> lock(mutex_);
  result.evaluations = evaluations_;
  result.failed_evaluations = failed_;
  result.best_history = history_;
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  std::ostringstream message;
  if (have_feasible_) {
    result.x = best_x_;
    result.best = best_;
  } else if (have_any_ok_) {
    result.x = least_violation_x_;
    result.best = least_violation_evaluation_;
    message << "no feasible design found; least scaled constraint violation "
            << least_violation_;
  } else {
    result.x.resize(0);
    result.best = ProblemEvaluation{};
    result.best.reason = first_failure_;
    message << "all " << evaluations_ << " evaluations failed; first reason: "
            << first_failure_;
  }
  result.message = message.str();
}

}  // namespace halfcar::internal

namespace halfcar::internal {

const ProblemEvaluation& PointCache::At(const Eigen::VectorXd& u) {
  if (u_.size() != u.size() || u_ != u) {
    evaluation_ = tracker_.EvaluateUnit(u);
    u_ = u;
  }
  return evaluation_;
}

const Eigen::MatrixXd* PointCache::JacobianAt(const Eigen::VectorXd& u) {
  if (jacobian_u_.size() != u.size() || jacobian_u_ != u) {
    const ProblemEvaluation& center = At(u);
    jacobian_ok_ =
        center.ok && gradient_.Jacobian(tracker_.counted_problem(), u.cwiseMax(0.0).cwiseMin(1.0),
                                        center, jacobian_);
    jacobian_u_ = u;
  }
  return jacobian_ok_ ? &jacobian_ : nullptr;
}

}  // namespace halfcar::internal
