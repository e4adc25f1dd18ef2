#include <cmath>

#include <gtest/gtest.h>

#include "optimization/optimizer.h"
#include "test_problems.h"

namespace halfcar {
namespace {

using testing::Linear;
using testing::Log;
using testing::MakeProblem;

// f(x) with x0 linear on [2, 6] and x1 log on [1e-2, 1e2]:
// m0 = sin(x0) exp(x1 / 10), m1 = x0^2 log(x1) + cos(x0 x1 / 10).
Problem Smooth() {
  return MakeProblem({Linear("/a", 2, 6, 3), Log("/b", 1e-2, 1e2, 1)}, {"/m0", "/m1"},
                     [](const Eigen::VectorXd& x) {
                       return Eigen::Vector2d(std::sin(x[0]) * std::exp(x[1] / 10),
                                              x[0] * x[0] * std::log(x[1]) +
                                                  std::cos(x[0] * x[1] / 10));
                     });
}

// Analytic d(metrics)/du by the chain rule: dx0/du0 = 4, dx1/du1 = x1 ln(10) 4.
Eigen::MatrixXd AnalyticJacobian(const Eigen::Vector2d& x) {
  Eigen::Matrix2d dm_dx;
  dm_dx << std::cos(x[0]) * std::exp(x[1] / 10), std::sin(x[0]) * std::exp(x[1] / 10) / 10,
      2 * x[0] * std::log(x[1]) - std::sin(x[0] * x[1] / 10) * x[1] / 10,
      x[0] * x[0] / x[1] - std::sin(x[0] * x[1] / 10) * x[0] / 10;
  const Eigen::Vector2d dx_du(4, x[1] * std::log(10.0) * 4);
  return dm_dx * dx_du.asDiagonal();
}

Eigen::MatrixXd Jacobian(const Problem& problem, const Eigen::VectorXd& u, double step,
                         int threads = 1) {
  auto provider = MakeCentralDifferenceGradient(threads, step);
  const ProblemEvaluation center = problem.evaluate(FromUnit(problem, u));
  Eigen::MatrixXd jacobian;
  EXPECT_TRUE(provider->Jacobian(problem, u, center, jacobian));
  return jacobian;
}

TEST(CentralDifferenceGradient, MatchesAnalyticJacobianInsideAndAtBounds) {
  const Problem problem = Smooth();
  for (const Eigen::Vector2d& u : {Eigen::Vector2d(0.3, 0.6), Eigen::Vector2d(0.0, 1.0),
                                  Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.999999, 0.5)}) {
    const Eigen::MatrixXd expected = AnalyticJacobian(FromUnit(problem, u));
    const Eigen::MatrixXd actual = Jacobian(problem, u, 1e-5);
    EXPECT_LT((actual - expected).norm(), 1e-6 * (1 + expected.norm())) << u.transpose();
  }
}

TEST(CentralDifferenceGradient, MatchesRichardsonExtrapolatedReference) {
  // Richardson extrapolation of central differences at h and h/2 is O(h^4): an independent,
  // more accurate reference that needs no derivative formula.
  const Problem problem = Smooth();
  const Eigen::Vector2d u(0.45, 0.7);
  const double h = 2e-3;
  auto central = [&](double step) {
    Eigen::Matrix2d d;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d plus = u, minus = u;
      plus[i] += step;
      minus[i] -= step;
      d.col(i) = (problem.evaluate(FromUnit(problem, plus)).metrics -
                  problem.evaluate(FromUnit(problem, minus)).metrics) / (2 * step);
    }
    return d;
  };
  const Eigen::Matrix2d reference = (4 * central(h / 2) - central(h)) / 3;
  const Eigen::MatrixXd analytic = AnalyticJacobian(FromUnit(problem, u));
  EXPECT_LT((reference - analytic).norm(), 1e-7 * analytic.norm());
  EXPECT_LT((Jacobian(problem, u, 1e-5) - reference).norm(), 1e-7 * analytic.norm());
}

TEST(CentralDifferenceGradient, ErrorScalesAsStepSquaredInsideAndAtBound) {
  const Problem problem = Smooth();
  for (const Eigen::Vector2d& u : {Eigen::Vector2d(0.4, 0.55), Eigen::Vector2d(0.0, 1.0)}) {
    const Eigen::MatrixXd expected = AnalyticJacobian(FromUnit(problem, u));
    const double e1 = (Jacobian(problem, u, 1e-3) - expected).norm();
    const double e2 = (Jacobian(problem, u, 5e-4) - expected).norm();
    const double e3 = (Jacobian(problem, u, 2.5e-4) - expected).norm();
    // Halving the step divides the error by 4 for a second-order formula.
    EXPECT_NEAR(e1 / e2, 4, 0.4) << u.transpose();
    EXPECT_NEAR(e2 / e3, 4, 0.4) << u.transpose();
  }
}

TEST(CentralDifferenceGradient, ThreadsGiveIdenticalResult) {
  const Problem problem = Smooth();
  const Eigen::Vector2d u(0.2, 0.9);
  EXPECT_EQ(Jacobian(problem, u, 1e-5, 1), Jacobian(problem, u, 1e-5, 4));
}

TEST(CentralDifferenceGradient, FailedNeighbourFallsBackToOneSide) {
  Problem problem = Smooth();
  const auto evaluate = problem.evaluate;
  // Designs with x0 > 4.2 fail; the center sits just below.
  problem.evaluate = [evaluate](const Eigen::VectorXd& x) {
    if (x[0] > 4.2) return ProblemEvaluation{false, "region fails", {}, 0, {}};
    return evaluate(x);
  };
  const double u0 = (4.2 - 2) / 4 - 1e-6;
  const Eigen::Vector2d u(u0, 0.5);
  const Eigen::MatrixXd expected = AnalyticJacobian(FromUnit(problem, u));
  const Eigen::MatrixXd actual = Jacobian(problem, u, 1e-5);
  EXPECT_LT((actual - expected).norm(), 1e-3 * expected.norm());
}

TEST(CentralDifferenceGradient, FailedCenterReportsFailure) {
  const Problem problem = Smooth();
  auto provider = MakeCentralDifferenceGradient(1);
  Eigen::MatrixXd jacobian;
  EXPECT_FALSE(provider->Jacobian(problem, Eigen::Vector2d(0.5, 0.5), ProblemEvaluation{}, jacobian));
}

}  // namespace
}  // namespace halfcar
