#include "optimization/problem.h"

#include <gtest/gtest.h>

#include "base/errors.h"
#include "test_problems.h"

namespace halfcar {
namespace {

using testing::Linear;
using testing::Log;
using testing::MakeProblem;

Problem TwoVariables() {
  return MakeProblem({Linear("/a", -2, 6, 0), Log("/b", 1, 1e5, 10)}, {"/f"},
                     [](const Eigen::VectorXd& x) { return Eigen::VectorXd::Constant(1, x[0]); });
}

TEST(UnitCoordinates, LinearAndLogMapsHitKnownValues) {
  const Problem problem = TwoVariables();
  const Eigen::VectorXd u = ToUnit(problem, Eigen::Vector2d(0, 100));
  EXPECT_DOUBLE_EQ(u[0], 0.25);  // (0 - -2) / 8
  EXPECT_DOUBLE_EQ(u[1], 0.4);   // log10(100) / 5
  const Eigen::VectorXd x = FromUnit(problem, Eigen::Vector2d(1, 0.6));
  EXPECT_DOUBLE_EQ(x[0], 6);
  EXPECT_NEAR(x[1], 1e3, 1e-9);
}

TEST(UnitCoordinates, RoundTripAndBoundsExact) {
  const Problem problem = TwoVariables();
  for (double t : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    const Eigen::Vector2d u(t, 1 - t);
    EXPECT_LT((ToUnit(problem, FromUnit(problem, u)) - u).norm(), 1e-12);
  }
  // The ends map exactly on the bounds (no design an ulp outside the box).
  EXPECT_EQ(FromUnit(problem, Eigen::Vector2d(0, 1))[1], 1e5);
  EXPECT_EQ(FromUnit(problem, Eigen::Vector2d(0, 0))[1], 1.0);
}

TEST(UnitCoordinates, LogScaleWithNonPositiveLowerIsRejected) {
  Problem problem = TwoVariables();
  problem.variables[1].lower = 0;
  EXPECT_THROW(ToUnit(problem, Eigen::Vector2d(0, 1)), InputError);
  EXPECT_EQ(CheckProblem(problem), "variable /b: log scale needs lower > 0, got 0");
}

TEST(UnitCoordinates, WrongSizeIsRejected) {
  EXPECT_THROW(ToUnit(TwoVariables(), Eigen::VectorXd::Zero(3)), InputError);
}

TEST(CheckProblem, NamesTheOffendingEntry) {
  EXPECT_EQ(CheckProblem(TwoVariables()), "");
  Problem problem = TwoVariables();
  problem.variables[0].initial = 7;
  EXPECT_EQ(CheckProblem(problem), "variable /a: initial 7 is outside [-2, 6]");
  problem = TwoVariables();
  problem.variables[0].upper = -2;
  EXPECT_EQ(CheckProblem(problem),
            "variable /a: bounds [-2, -2] must be finite with lower < upper");
  problem = TwoVariables();
  problem.objectives[0].metric = 3;
  EXPECT_EQ(CheckProblem(problem), "objective metric index 3 is outside [0, 1)");
  problem = TwoVariables();
  Constraint c;
  c.metric = 0;
  c.min = 2;
  c.max = 1;
  problem.constraints = {c};
  EXPECT_EQ(CheckProblem(problem), "constraint on /f: needs finite min <= max, got min 2, max 1");
  problem.constraints[0] = Constraint{};
  EXPECT_EQ(CheckProblem(problem), "constraint on /f has neither min nor max");
}

}  // namespace
}  // namespace halfcar
