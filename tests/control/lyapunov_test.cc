#include "control/lyapunov.h"

#include <Eigen/LU>
#include <gtest/gtest.h>
#include <unsupported/Eigen/KroneckerProduct>

#include "base/errors.h"

namespace halfcar {
namespace {

TEST(Lyap, ScalarCaseIsAnalytic) {
  Eigen::MatrixXd A(1, 1), Q(1, 1);
  A << -2.0;
  Q << 3.0;
  EXPECT_NEAR(Lyap(A, Q)(0, 0), 0.75, 1e-15);  // 2 a x + q = 0
}

TEST(Lyap, MatchesKroneckerSolveForANonNormalStableMatrix) {
  Eigen::MatrixXd A(3, 3);
  A << -1, 50, 0, 0, -2, 30, 0.1, 0, -0.5;
  Eigen::MatrixXd Q(3, 3);
  Q << 2, 0.3, 0, 0.3, 1, 0.1, 0, 0.1, 4;
  const Eigen::MatrixXd X = Lyap(A, Q);
  // vec(A X + X A') = (I (x) A + A (x) I) vec(X).
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd L = Eigen::kroneckerProduct(I, A) + Eigen::kroneckerProduct(A, I);
  const Eigen::VectorXd x = L.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(Q.data(), 9));
  const Eigen::MatrixXd Xk = Eigen::Map<const Eigen::MatrixXd>(x.data(), 3, 3);
  EXPECT_LT((X - Xk).norm(), 1e-11 * Xk.norm());
  EXPECT_LT(LyapunovRelativeResidual(A, Q, X), 1e-13);
  EXPECT_LT((X - X.transpose()).norm(), 1e-14 * X.norm());
}

TEST(Lyap, SingularEquationIsReportedNotReturned) {
  Eigen::MatrixXd A(2, 2);
  A << 1, 0, 0, -1;  // lambda_1 + lambda_2 = 0
  EXPECT_THROW(Lyap(A, Eigen::MatrixXd::Identity(2, 2)), SolverError);
}

}  // namespace
}  // namespace halfcar
