#include "optimization/evaluation_tracker.h"

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "test_problems.h"

namespace halfcar::internal {
namespace {

using testing::Linear;
using testing::MakeProblem;

// x0 in [0, 4], x1 in [-1, 1]; metrics f = x0 + 2 (objective), d = x0 - x1 <= 2 (scale 2),
// y = x1 >= -0.5 (scale 0.5). Unit points with quarter steps map to exact physical values.
Problem SmallProblem() {
  Problem problem = MakeProblem(
      {Linear("/x0", 0, 4, 1), Linear("/x1", -1, 1, 0)}, {"/f", "/d", "/y"},
      [](const Eigen::VectorXd& x) { return Eigen::Vector3d(x[0] + 2, x[0] - x[1], x[1]); });
  Constraint d;
  d.metric = 1;
  d.max = 2;
  Constraint y;
  y.metric = 2;
  y.min = -0.5;
  problem.constraints = {d, y};
  return problem;
}

// The unit point of physical (x0, x1) in SmallProblem.
Eigen::VectorXd Unit(double x0, double x1) { return Eigen::Vector2d(x0 / 4, (x1 + 1) / 2); }

ProblemEvaluation Ok(const Eigen::VectorXd& metrics) {
  ProblemEvaluation e;
  e.ok = true;
  e.metrics = metrics;
  return e;
}

TEST(MakeInequalities, OneSignedScaledRowPerBound) {
  Problem problem = SmallProblem();
  Constraint both;  // two bounds on one metric: two rows, min first
  both.metric = 0;
  both.min = -3;
  both.max = 4;
  Constraint zero;  // a zero bound cannot scale: 1
  zero.metric = 2;
  zero.max = 0;
  Constraint given;  // an explicit scale wins over |bound|
  given.metric = 1;
  given.min = 10;
  given.scale = 0.25;
  problem.constraints = {both, zero, given};
  const std::vector<ScaledInequality> c = MakeInequalities(problem);
  ASSERT_EQ(c.size(), 4u);
  auto expect = [&](size_t i, int metric, double bound, double sign, double scale) {
    EXPECT_EQ(c[i].metric, metric) << i;
    EXPECT_EQ(c[i].bound, bound) << i;
    EXPECT_EQ(c[i].sign, sign) << i;
    EXPECT_EQ(c[i].scale, scale) << i;
  };
  expect(0, 0, -3, -1, 3);
  expect(1, 0, 4, 1, 4);
  expect(2, 2, 0, 1, 1);
  expect(3, 1, 10, -1, 0.25);
}

TEST(MaxViolation, LargestScaledExcessOrZero) {
  const std::vector<ScaledInequality> c = MakeInequalities(SmallProblem());
  // d = 1 <= 2, y = 0 >= -0.5: feasible, 0 even though both rows are negative.
  EXPECT_EQ(MaxViolation(c, Eigen::Vector3d(3, 1, 0)), 0.0);
  // d = 3: (3 - 2) / 2 = 0.5; y = -0.6: -(-0.6 + 0.5) / 0.5 = 0.2.
  EXPECT_DOUBLE_EQ(MaxViolation(c, Eigen::Vector3d(0, 3, -0.6)), 0.5);
  // y = -1.5: 2, above d's 0.5.
  EXPECT_DOUBLE_EQ(MaxViolation(c, Eigen::Vector3d(0, 3, -1.5)), 2.0);
}

TEST(MinimizeSenseObjective, MaximizedObjectivesAreNegated) {
  Problem problem = SmallProblem();
  problem.objectives = {Objective{1, false, {}}, Objective{2, true, {}}};
  const Eigen::Vector3d metrics(7, 3, 5);
  EXPECT_EQ(MinimizeSenseObjective(problem, 0, metrics), 3.0);
  EXPECT_EQ(MinimizeSenseObjective(problem, 1, metrics), -5.0);
  EXPECT_EQ(MinimizeSenseObjectives(problem, metrics), Eigen::Vector2d(3, -5));
}

// Scaled objectives have magnitude 1 at the first success, so "well above" means a margin of
// the order of what was seen, not a huge constant that would wreck a model-based backend.
TEST(FailedObjectiveValue, WellAboveEverythingSeenAndFinite) {
  for (double seen : {1.0, 3.5, 1e6}) {
    const double failed = FailedObjectiveValue(seen);
    EXPECT_GE(failed, 2 * seen);
    EXPECT_LE(failed, 4 * seen);
    EXPECT_TRUE(std::isfinite(failed));
  }
}

Problem WithEvaluate(std::function<ProblemEvaluation(const Eigen::VectorXd&)> evaluate) {
  Problem problem = SmallProblem();
  problem.evaluate = std::move(evaluate);
  return problem;
}

TEST(SafeEvaluate, ExceptionsBecomeFailuresWithTheirMessage) {
  const Eigen::Vector2d x(1, 0);
  const ProblemEvaluation e =
      SafeEvaluate(WithEvaluate([](const Eigen::VectorXd&) -> ProblemEvaluation {
                     throw std::runtime_error("no stabilizing controller");
                   }),
                   x);
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.reason, "no stabilizing controller");
  EXPECT_GE(e.wall_time, 0.0);
  const ProblemEvaluation unknown = SafeEvaluate(
      WithEvaluate([](const Eigen::VectorXd&) -> ProblemEvaluation { throw 42; }), x);
  EXPECT_FALSE(unknown.ok);
  EXPECT_EQ(unknown.reason, "unknown exception");
}

TEST(SafeEvaluate, FailureWithoutReasonGetsOne) {
  const ProblemEvaluation e =
      SafeEvaluate(WithEvaluate([](const Eigen::VectorXd&) { return ProblemEvaluation{}; }),
                   Eigen::Vector2d(1, 0));
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.reason, "evaluation failed");
}

TEST(SafeEvaluate, WrongMetricCountIsAFailure) {
  const ProblemEvaluation e = SafeEvaluate(
      WithEvaluate([](const Eigen::VectorXd&) { return Ok(Eigen::Vector2d(1, 2)); }),
      Eigen::Vector2d(1, 0));
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.reason, "evaluate returned 2 metrics, expected 3");
}

TEST(SafeEvaluate, NonFiniteObjectiveOrConstrainedMetricIsAFailure) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d x(1, 0);
  auto returning = [](Eigen::Vector3d m) {
    return WithEvaluate([m](const Eigen::VectorXd&) { return Ok(m); });
  };
  const ProblemEvaluation objective = SafeEvaluate(returning({nan, 1, 0}), x);
  EXPECT_FALSE(objective.ok);
  EXPECT_EQ(objective.reason, "metric /f is not finite");
  const ProblemEvaluation constrained = SafeEvaluate(returning({1, 1, -inf}), x);
  EXPECT_FALSE(constrained.ok);
  EXPECT_EQ(constrained.reason, "metric /y is not finite");
  // A metric nobody optimizes or bounds may be anything.
  Problem loose = returning({1, nan, 0});
  loose.constraints = {loose.constraints[1]};
  const ProblemEvaluation unused = SafeEvaluate(loose, x);
  EXPECT_TRUE(unused.ok) << unused.reason;
  EXPECT_TRUE(unused.reason.empty());
}

TEST(SafeEvaluate, PassesAGoodEvaluationThrough) {
  const ProblemEvaluation e = SafeEvaluate(SmallProblem(), Eigen::Vector2d(1, 0.5));
  ASSERT_TRUE(e.ok);
  EXPECT_EQ(e.metrics, Eigen::Vector3d(3, 0.5, 0.5));
}

TEST(EvaluationTracker, BudgetIsAHardCapAndRefusalsAreNotCounted) {
  Problem problem = SmallProblem();
  auto calls = std::make_shared<int>(0);
  const auto evaluate = problem.evaluate;
  problem.evaluate = [calls, evaluate](const Eigen::VectorXd& x) {
    ++*calls;
    return evaluate(x);
  };
  EvaluationTracker tracker(problem, OptimizerOptions{}, 3, 0, {});
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(tracker.BudgetExhausted()) << k;
    EXPECT_TRUE(tracker.EvaluateUnit(Unit(1, 0)).ok);
  }
  EXPECT_TRUE(tracker.BudgetExhausted());
  const ProblemEvaluation refused = tracker.EvaluateUnit(Unit(1, 0));
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(refused.reason, "evaluation budget spent");
  // Gradient providers go through counted_problem, which the budget binds too.
  EXPECT_FALSE(tracker.counted_problem().evaluate(Eigen::Vector2d(1, 0)).ok);
  EXPECT_EQ(*calls, 3);
  OptimizationResult result;
  tracker.FillResult(result);
  EXPECT_EQ(result.evaluations, 3);
  EXPECT_EQ(result.failed_evaluations, 0);
  EXPECT_EQ(result.best_history.size(), 3u);
}

TEST(EvaluationTracker, BudgetHoldsUnderConcurrentCalls) {
  Problem problem = SmallProblem();
  auto calls = std::make_shared<std::atomic<int>>(0);
  const auto evaluate = problem.evaluate;
  problem.evaluate = [calls, evaluate](const Eigen::VectorXd& x) {
    ++*calls;
    return evaluate(x);
  };
  EvaluationTracker tracker(problem, OptimizerOptions{}, 50, 0, {});
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int k = 0; k < 40; ++k) tracker.EvaluateUnit(Unit(1, 0));
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(calls->load(), 50);
  OptimizationResult result;
  tracker.FillResult(result);
  EXPECT_EQ(result.evaluations, 50);
}

TEST(EvaluationTracker, EvaluateUnitClampsIntoTheBox) {
  Problem problem = SmallProblem();
  auto seen = std::make_shared<std::vector<Eigen::VectorXd>>();
  const auto evaluate = problem.evaluate;
  problem.evaluate = [seen, evaluate](const Eigen::VectorXd& x) {
    seen->push_back(x);
    return evaluate(x);
  };
  EvaluationTracker tracker(problem, OptimizerOptions{}, 10, 0, {});
  tracker.EvaluateUnit(Eigen::Vector2d(-0.5, 1.5));
  ASSERT_EQ(seen->size(), 1u);
  EXPECT_EQ((*seen)[0], Eigen::Vector2d(0, 1));
}

// Designs in order (x0, x1) -> (f, d, y), feasible when d <= 2 and y >= -0.5:
//   (3, -1) -> (5, 4, -1)   infeasible, scaled violations (1, 1)
//   (1,  0) -> (3, 1,  0)   feasible
//   (2, -1) -> (4, 3, -1)   infeasible, cheaper than nothing feasible
//   (0,  0) -> (2, 0,  0)   feasible, best
//   (2, .5) -> (4, 1.5, .5) feasible, worse
// plus one failure (x0 = 4 throws).
TEST(EvaluationTracker, TracksTheBestFeasibleDesignHistoryFailuresAndProgress) {
  Problem problem = SmallProblem();
  const auto evaluate = problem.evaluate;
  problem.evaluate = [evaluate](const Eigen::VectorXd& x) {
    if (x[0] == 4) throw std::runtime_error("x0 = 4 is broken");
    return evaluate(x);
  };
  std::vector<int> progress_counts;
  std::vector<bool> progress_feasible;
  EvaluationTracker tracker(problem, OptimizerOptions{}, 100, 10,
                            [&](int evaluations, double, bool feasible) {
                              progress_counts.push_back(evaluations);
                              progress_feasible.push_back(feasible);
                            });
  const std::vector<Eigen::Vector2d> designs = {{3, -1}, {1, 0}, {4, 0}, {2, -1}, {0, 0}, {2, 0.5}};
  for (const Eigen::Vector2d& x : designs) tracker.EvaluateUnit(Unit(x[0], x[1]));
  EXPECT_TRUE(tracker.found_feasible());
  OptimizationResult result;
  tracker.FillResult(result);
  EXPECT_EQ(result.evaluations, 6);
  EXPECT_EQ(result.failed_evaluations, 1);
  EXPECT_EQ(result.x, Eigen::Vector2d(0, 0));
  EXPECT_EQ(result.best.metrics, Eigen::Vector3d(2, 0, 0));
  EXPECT_TRUE(result.message.empty()) << result.message;
  // Best feasible objective after each evaluation, NaN while none is feasible.
  ASSERT_EQ(result.best_history.size(), 6u);
  EXPECT_TRUE(std::isnan(result.best_history[0]));
  const std::vector<double> rest(result.best_history.begin() + 1, result.best_history.end());
  EXPECT_EQ(rest, (std::vector<double>{3, 3, 3, 2, 2}));
  // Counts continue from the offset (multi-start, Pareto sweeps).
  EXPECT_EQ(progress_counts, (std::vector<int>{11, 12, 13, 14, 15, 16}));
  EXPECT_EQ(progress_feasible, (std::vector<bool>{false, true, true, true, true, true}));
}

TEST(EvaluationTracker, HistoryIsInTheMaximizedMetricsOwnSense) {
  Problem problem = SmallProblem();
  problem.objectives[0].maximize = true;
  EvaluationTracker tracker(problem, OptimizerOptions{}, 100, 0, {});
  for (double x0 : {1.0, 0.0, 2.0}) tracker.EvaluateUnit(Unit(x0, 0));
  OptimizationResult result;
  tracker.FillResult(result);
  EXPECT_EQ(result.best_history, (std::vector<double>{3, 3, 4}));
  EXPECT_EQ(result.x, Eigen::Vector2d(2, 0));
}

TEST(EvaluationTracker, WithoutFeasibleDesignReportsTheLeastViolation) {
  const Problem problem = SmallProblem();  // the tracker keeps a reference
  EvaluationTracker tracker(problem, OptimizerOptions{}, 100, 0, {});
  // Scaled violations: (3, -1) -> max(1, 1) = 1; (4, 1) -> d = 3: 0.5; (1, -1) -> y: 1.
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(3, -1), Eigen::Vector2d(4, 1),
                                   Eigen::Vector2d(1, -1)}) {
    tracker.EvaluateUnit(Unit(x[0], x[1]));
  }
  EXPECT_FALSE(tracker.found_feasible());
  OptimizationResult result;
  tracker.FillResult(result);
  EXPECT_EQ(result.x, Eigen::Vector2d(4, 1));
  EXPECT_EQ(result.message, "no feasible design found; least scaled constraint violation 0.5");
  EXPECT_TRUE(std::isnan(result.best_history.back()));
}

TEST(EvaluationTracker, ConstraintToleranceDecidesFeasibility) {
  OptimizerOptions options;
  options.constraint_tolerance = 0.3;
  const Problem problem = SmallProblem();
  EvaluationTracker tracker(problem, options, 100, 0, {});
  tracker.EvaluateUnit(Unit(0, -0.6));  // y: -(-0.6 + 0.5) / 0.5 = 0.2 <= 0.3
  EXPECT_TRUE(tracker.found_feasible());
  EvaluationTracker strict(problem, OptimizerOptions{}, 100, 0, {});
  strict.EvaluateUnit(Unit(0, -0.6));
  EXPECT_FALSE(strict.found_feasible());
}

TEST(EvaluationTracker, AllFailedKeepsTheFirstReason) {
  Problem problem = WithEvaluate([](const Eigen::VectorXd& x) -> ProblemEvaluation {
    throw std::runtime_error(x[0] < 2 ? "first" : "second");
  });
  EvaluationTracker tracker(problem, OptimizerOptions{}, 100, 0, {});
  tracker.EvaluateUnit(Unit(1, 0));
  tracker.EvaluateUnit(Unit(3, 0));
  OptimizationResult result;
  tracker.FillResult(result);
  EXPECT_EQ(result.failed_evaluations, 2);
  EXPECT_EQ(result.x.size(), 0);
  EXPECT_FALSE(result.best.ok);
  EXPECT_EQ(result.best.reason, "first");
  EXPECT_EQ(result.message, "all 2 evaluations failed; first reason: first");
}

// The objective is divided by |objective| at the first successful design; inequalities by
// their own scales. Gradients are the same linear maps applied to the metrics' Jacobian.
TEST(EvaluationTracker, ScaledValuesAndGradientsFromTheMetricJacobian) {
  for (bool maximize : {false, true}) {
    SCOPED_TRACE(maximize ? "maximize" : "minimize");
    Problem problem = SmallProblem();
    problem.objectives[0].maximize = maximize;
    const double sign = maximize ? -1 : 1;
    EvaluationTracker tracker(problem, OptimizerOptions{}, 100, 0, {});
    EXPECT_EQ(tracker.inequality_count(), 2);
    // Before any success the scale is 1.
    EXPECT_EQ(tracker.ScaledObjective(Ok(Eigen::Vector3d(6, 0, 0))), sign * 6);
    tracker.EvaluateUnit(Unit(2, 0));  // f = 4: the scale
    tracker.EvaluateUnit(Unit(4, 1));  // f = 6
    const ProblemEvaluation e = Ok(Eigen::Vector3d(3, 3, -1));
    EXPECT_DOUBLE_EQ(tracker.ScaledObjective(e), sign * 3.0 / 4.0);
    // d: (3 - 2) / 2 = 0.5; y: -(-1 + 0.5) / 0.5 = 1.
    const Eigen::VectorXd c = tracker.ScaledInequalities(e);
    ASSERT_EQ(c.size(), 2);
    EXPECT_DOUBLE_EQ(c[0], 0.5);
    EXPECT_DOUBLE_EQ(c[1], 1.0);
    EXPECT_DOUBLE_EQ(tracker.largest_objective_magnitude(), 6.0 / 4.0);

    Eigen::MatrixXd J(3, 2);  // d(f, d, y)/du
    J << 1, 2, 3, 4, 5, 6;
    const Eigen::VectorXd g = tracker.ObjectiveGradient(J);
    ASSERT_EQ(g.size(), 2);
    EXPECT_DOUBLE_EQ(g[0], sign * 1.0 / 4);
    EXPECT_DOUBLE_EQ(g[1], sign * 2.0 / 4);
    const Eigen::MatrixXd Jc = tracker.InequalityJacobian(J);
    ASSERT_EQ(Jc.rows(), 2);
    ASSERT_EQ(Jc.cols(), 2);
    EXPECT_DOUBLE_EQ(Jc(0, 0), 3.0 / 2);  // +d / 2
    EXPECT_DOUBLE_EQ(Jc(0, 1), 4.0 / 2);
    EXPECT_DOUBLE_EQ(Jc(1, 0), -5.0 / 0.5);  // -y / 0.5
    EXPECT_DOUBLE_EQ(Jc(1, 1), -6.0 / 0.5);
  }
}

// The scale is |f| of the first success, failures before it do not set it; a zero objective
// cannot scale and gives 1.
TEST(EvaluationTracker, ZeroFirstObjectiveScalesByOne) {
  Problem problem = SmallProblem();
  problem.objectives[0].metric = 2;  // y = x1, zero at x1 = 0
  problem.constraints.clear();
  EvaluationTracker tracker(problem, OptimizerOptions{}, 100, 0, {});
  tracker.EvaluateUnit(Unit(1, 0));
  EXPECT_EQ(tracker.ScaledObjective(Ok(Eigen::Vector3d(0, 0, 0.75))), 0.75);
  EXPECT_EQ(tracker.largest_objective_magnitude(), 1.0);
}

TEST(EvaluationTracker, TimeLimit) {
  const Problem problem = SmallProblem();
  EvaluationTracker unlimited(problem, OptimizerOptions{}, 100, 0, {});
  EXPECT_FALSE(unlimited.TimeExhausted());
  OptimizerOptions options;
  options.max_time = 1e-3;
  EvaluationTracker limited(problem, options, 100, 0, {});
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(limited.TimeExhausted());
}

}  // namespace
}  // namespace halfcar::internal
