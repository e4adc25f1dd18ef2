#include "optimization/optimizer.h"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "optimization/optimizer_backend.h"
#include "test_problems.h"

namespace halfcar {
namespace {

using testing::ConstrainedQuadratic;
using testing::Linear;
using testing::Log;
using testing::MakeProblem;

OptimizerOptions Nlopt(const std::string& algorithm, int max_evaluations = 2000) {
  OptimizerOptions options;
  options.library = "nlopt";
  options.algorithm = algorithm;
  options.max_evaluations = max_evaluations;
  return options;
}

void ExpectKktPoint(const OptimizationResult& result, double tolerance) {
  ASSERT_EQ(result.x.size(), 2) << result.message;
  EXPECT_NEAR(result.x[0], 1.5, tolerance) << result.termination;
  EXPECT_NEAR(result.x[1], 0.5, tolerance) << result.termination;
  EXPECT_NEAR(result.best.metrics[0], 0.5, 2 * tolerance);
  EXPECT_LE(result.best.metrics[1], 2 + 1e-5);
}

TEST(Optimize, IpoptFindsKktPointOfConstrainedQuadratic) {
  const OptimizationResult result = Optimize(ConstrainedQuadratic(), OptimizerOptions{});
  EXPECT_TRUE(result.success) << result.termination << ": " << result.message;
  EXPECT_EQ(result.termination, "Solve_Succeeded");
  ExpectKktPoint(result, 1e-4);
  EXPECT_EQ(result.failed_evaluations, 0);
  EXPECT_EQ(static_cast<int>(result.best_history.size()), result.evaluations);
}

TEST(Optimize, NloptLocalAlgorithmsFindKktPoint) {
  for (const std::string algorithm : {"LD_SLSQP", "LN_COBYLA", "LD_MMA", "AUGLAG:LD_LBFGS"}) {
    SCOPED_TRACE(algorithm);
    const OptimizationResult result = Optimize(ConstrainedQuadratic(), Nlopt(algorithm));
    EXPECT_TRUE(result.success) << result.termination << ": " << result.message;
    ExpectKktPoint(result, 2e-3);
  }
}

TEST(Optimize, NloptGlobalAlgorithmsGetCloseWithinBudget) {
  // ISRES takes the constraints itself; DIRECT_L takes bounds only and runs inside AUGLAG.
  for (const std::string algorithm : {"GN_ISRES", "GN_DIRECT_L"}) {
    SCOPED_TRACE(algorithm);
    const OptimizationResult result = Optimize(ConstrainedQuadratic(), Nlopt(algorithm, 3000));
    EXPECT_TRUE(result.success) << result.termination << ": " << result.message;
    EXPECT_EQ(result.termination, "MAXEVAL_REACHED");
    EXPECT_LE(result.evaluations, 3000);
    // Stochastic / sampling search with a small budget: near, not at, the KKT point.
    ExpectKktPoint(result, 0.1);
    EXPECT_LT(result.best.metrics[0], 0.52);
  }
}

TEST(Optimize, MaximizeIsMinimizeOfTheNegative) {
  Problem problem = ConstrainedQuadratic();
  const auto evaluate = problem.evaluate;
  problem.evaluate = [evaluate](const Eigen::VectorXd& x) {
    ProblemEvaluation e = evaluate(x);
    e.metrics[0] = -e.metrics[0];
    return e;
  };
  problem.objectives[0].maximize = true;
  const OptimizationResult result = Optimize(problem, OptimizerOptions{});
  EXPECT_TRUE(result.success);
  EXPECT_NEAR(result.x[0], 1.5, 1e-4);
  EXPECT_NEAR(result.best.metrics[0], -0.5, 1e-4);
  // History is in the metric's own sense: non-decreasing for a maximized metric.
  for (size_t i = 1; i < result.best_history.size(); ++i) {
    if (!std::isnan(result.best_history[i - 1])) {
      EXPECT_GE(result.best_history[i], result.best_history[i - 1]);
    }
  }
}

// x/300 + 300/x on a log scale 1..1e5: minimum 2 at x = 300.
Problem LogScaled() {
  return MakeProblem({Log("/k", 1, 1e5, 3e4)}, {"/f"}, [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd::Constant(1, x[0] / 300 + 300 / x[0]);
  });
}

TEST(Optimize, LogScaleVariableSpanningFiveDecades) {
  for (const OptimizerOptions& options : {OptimizerOptions{}, Nlopt("LD_SLSQP"),
                                          Nlopt("LN_BOBYQA")}) {
    SCOPED_TRACE(options.AlgorithmName());
    const OptimizationResult result = Optimize(LogScaled(), options);
    EXPECT_TRUE(result.success) << result.termination;
    EXPECT_NEAR(result.x[0] / 300, 1, 1e-3);
    EXPECT_NEAR(result.best.metrics[0], 2, 1e-6);
  }
}

// The quadratic, failing in a disk across the path from the initial design (where Ipopt's
// iterates pass), beyond the active constraint (x0 + x1 > 2.2) and, with `near_optimum`,
// also along the constraint beyond the optimum (x0 > 1.8, where SLSQP's steps land).
Problem FailingQuadratic(std::atomic<int>& failures, bool near_optimum) {
  Problem problem = ConstrainedQuadratic();
  const auto evaluate = problem.evaluate;
  problem.evaluate = [evaluate, &failures, near_optimum](const Eigen::VectorXd& x) {
    const bool along = near_optimum ? x[0] > 1.8 && x[0] + x[1] > 1.95 : x[0] > 2.0;
    if ((x - Eigen::Vector2d(0.52, -0.87)).norm() < 0.25 || x[0] + x[1] > 2.2 || along) {
      ++failures;
      return ProblemEvaluation{false, "no stabilizing controller", {}, 0, {}};
    }
    return evaluate(x);
  };
  return problem;
}

TEST(Optimize, FailedEvaluationsAreCountedAndAvoided) {
  struct Case {
    OptimizerOptions options;
    bool near_optimum;
  };
  // Model-based derivative-free methods (COBYLA, BOBYQA) build their model from the failure
  // value too and can stall on a failure region touching the optimum
  // (docs/optimization.md), so they meet the farther one.
  for (const Case& c : {Case{OptimizerOptions{}, true}, Case{Nlopt("LD_SLSQP"), true},
                        Case{Nlopt("LN_COBYLA"), false}, Case{Nlopt("LN_BOBYQA"), false}}) {
    SCOPED_TRACE(c.options.AlgorithmName());
    std::atomic<int> failures{0};
    const OptimizationResult result = Optimize(FailingQuadratic(failures, c.near_optimum),
                                               c.options);
    EXPECT_TRUE(result.success) << result.termination << ": " << result.message;
    ExpectKktPoint(result, 2e-3);
    EXPECT_GT(result.failed_evaluations, 0);
    EXPECT_EQ(result.failed_evaluations, failures.load());
  }
}

TEST(Optimize, ThrownEvaluationIsAFailureNotACrash) {
  Problem problem = ConstrainedQuadratic();
  problem.evaluate = [](const Eigen::VectorXd&) -> ProblemEvaluation {
    throw SolverError("Riccati equation has no stabilizing solution");
  };
  const OptimizationResult result = Optimize(problem, OptimizerOptions{});
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.failed_evaluations, result.evaluations);
  EXPECT_EQ(result.message, "all 1 evaluations failed; first reason: Riccati equation has no "
                            "stabilizing solution");
}

TEST(Optimize, InfeasibleProblemIsReported) {
  Problem problem = ConstrainedQuadratic();
  problem.constraints[0].max = -10;  // x0 + x1 <= -10 impossible in the box
  const OptimizationResult result = Optimize(problem, Nlopt("LD_SLSQP"));
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.message.find("no feasible design found"), std::string::npos)
      << result.message;
}

TEST(Optimize, EvaluationBudgetIsAHardCap) {
  for (const OptimizerOptions& options : {OptimizerOptions{}, Nlopt("LD_SLSQP"),
                                          Nlopt("LN_COBYLA")}) {
    OptimizerOptions limited = options;
    limited.max_evaluations = 12;
    const OptimizationResult result = Optimize(ConstrainedQuadratic(), limited);
    EXPECT_FALSE(result.success);
    EXPECT_LE(result.evaluations, 12);
    EXPECT_TRUE(result.termination == "Maximum_Evaluations_Exceeded" ||
                result.termination == "MAXEVAL_REACHED")
        << result.termination;
  }
}

// Two wells: a shallow one near the initial design (x = 0.8, f = 0.5) and the deep one at
// x = -0.6 (f = 0), separated by a ridge.
Problem TwoWells() {
  return MakeProblem({Linear("/x", -1, 1, 0.9)}, {"/f"}, [](const Eigen::VectorXd& x) {
    const double shallow = std::pow(x[0] - 0.8, 2) + 0.5;
    const double deep = 4 * std::pow(x[0] + 0.6, 2);
    return Eigen::VectorXd::Constant(1, std::min(shallow, deep));
  });
}

TEST(Optimize, MultiStartFindsTheDeepWellReproducibly) {
  OptimizerOptions options = Nlopt("LN_BOBYQA", 1000);
  const OptimizationResult single = Optimize(TwoWells(), options);
  EXPECT_NEAR(single.x[0], 0.8, 1e-3);
  options.starts = 6;
  options.seed = 7;
  const OptimizationResult multi = Optimize(TwoWells(), options);
  EXPECT_TRUE(multi.success);
  EXPECT_NEAR(multi.x[0], -0.6, 1e-3);
  const OptimizationResult again = Optimize(TwoWells(), options);
  EXPECT_EQ(again.x, multi.x);
  EXPECT_EQ(again.evaluations, multi.evaluations);
}

TEST(Optimize, ProgressReportsEveryEvaluation) {
  int calls = 0, last = 0;
  const OptimizationResult result =
      Optimize(ConstrainedQuadratic(), Nlopt("LN_COBYLA"), {}, [&](int e, double, bool) {
        ++calls;
        EXPECT_EQ(e, last + 1);
        last = e;
      });
  EXPECT_EQ(calls, result.evaluations);
}

// The NLopt backend's check of an algorithm name (what OptimizerOptions::IsValid reports).
std::string CheckNloptAlgorithm(const std::string& name) {
  return internal::NloptBackend().CheckAlgorithm(name);
}

TEST(CheckNloptAlgorithm, UnknownNameListsExamples) {
  EXPECT_EQ(CheckNloptAlgorithm("LD_SLSQP"), "");
  EXPECT_EQ(CheckNloptAlgorithm("GN_ISRES"), "");
  EXPECT_EQ(CheckNloptAlgorithm("G_MLSL_LDS:LN_BOBYQA"), "");
  const std::string error = CheckNloptAlgorithm("LD_FOO");
  EXPECT_NE(error.find("unknown NLopt algorithm 'LD_FOO'"), std::string::npos) << error;
  EXPECT_NE(error.find("LD_SLSQP"), std::string::npos);
  EXPECT_NE(error.find("LN_COBYLA"), std::string::npos);
  EXPECT_NE(error.find("GN_ISRES"), std::string::npos);
  EXPECT_EQ(CheckNloptAlgorithm("AUGLAG"),
            "NLopt algorithm 'AUGLAG' needs a subsidiary one: write AUGLAG:<algorithm>, e.g. "
            "AUGLAG:LN_BOBYQA");
  EXPECT_NE(CheckNloptAlgorithm("LN_COBYLA:LD_MMA").find("takes no subsidiary"),
            std::string::npos);
}

TEST(Optimize, InvalidOptionsAreRejectedNamingTheField) {
  EXPECT_THROW(Optimize(ConstrainedQuadratic(), Nlopt("LD_FOO")), std::invalid_argument);
  OptimizerOptions options;
  options.starts = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why, "starts: 0 is not allowed (expected an integer in [1, 1000])");
  try {
    Optimize(ConstrainedQuadratic(), options);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "OptimizerOptions: starts: 0 is not allowed (expected an integer in [1, 1000])");
  }
  options = OptimizerOptions{};
  options.relative_tolerance = 1.0;
  EXPECT_FALSE(options.IsValid(nullptr));
  EXPECT_TRUE(OptimizerOptions{}.IsValid(nullptr));
  // A start point of the wrong size is a problem input error, not an option one.
  EXPECT_THROW(Optimize(ConstrainedQuadratic(), OptimizerOptions{}, Eigen::VectorXd::Zero(3)),
               InputError);
}

}  // namespace
}  // namespace halfcar
