#include "numerics/modal_decomposition.h"

#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "control/lyapunov.h"
#include "control/preview_lqr.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// Entries uniform in [-1, 1] from a seeded engine (not Eigen's Random, which draws from the
// process-wide std::rand).
Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd R(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) R(i, j) = u(rng);
  }
  return R;
}

// A stable matrix with real modes and complex pairs, non-normal: Q diag-blocks Q^-1.
Eigen::MatrixXd StableTestMatrix(int n, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  int k = 0;
  for (; k + 1 < n; k += 2) {  // pairs -a +- ib
    const double a = 0.5 + k, b = 3.0 + 2 * k;
    D(k, k) = D(k + 1, k + 1) = -a;
    D(k, k + 1) = b;
    D(k + 1, k) = -b;
  }
  if (k < n) D(k, k) = -0.1;  // one slow real mode
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) + 0.3 * RandomMatrix(n, n, rng);
  return P * D * P.inverse();
}

// The closed loop of the seed vehicle (the matrix the fixed point decomposes).
Eigen::MatrixXd SeedClosedLoop() {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  return DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed).Ac;
}

void ExpectValidDecomposition(const Eigen::MatrixXd& A, const ModalDecomposition& m) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXcd Ac = A.cast<std::complex<double>>();
  EXPECT_LT((Ac * m.V - m.V * m.lambda.asDiagonal()).norm(), 1e-12 * A.norm() * m.V.norm());
  EXPECT_LT((m.U * m.V - Eigen::MatrixXcd::Identity(n, n)).norm(), 1e-12);
  // The real form: A T = T D, T^-1 T = I, D block diagonal with the same spectrum.
  EXPECT_LT((A * m.T - m.T * m.D).norm(), 1e-12 * A.norm() * m.T.norm());
  EXPECT_LT((m.T_inv * m.T - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-12);
  const Eigen::VectorXcd d_eig = m.D.eigenvalues();
  for (Eigen::Index k = 0; k < n; ++k) {
    EXPECT_LT((d_eig.array() - m.lambda[k]).abs().minCoeff(), 1e-12 * m.lambda.cwiseAbs().maxCoeff());
  }
}

TEST(Diagonalize, ReconstructsFixedSizeAndDynamicMatrices) {
  for (const Eigen::MatrixXd& A :
       {StableTestMatrix(10, 1) /* fixed-size path */, StableTestMatrix(7, 2) /* dynamic, odd */,
        SeedClosedLoop()}) {
    ExpectValidDecomposition(A, Diagonalize(A));
  }
}

// Each complex mode's partner has the conjugate eigenvalue and eigenvector, exactly; real
// modes (and every mode of a decomposition without the real form) are their own.
TEST(ConjugateModes, PairsEachComplexModeWithItsExactConjugate) {
  // The test matrices' modes are pairs but for one real mode at odd size; the seed's are
  // whatever its closed loop has (-1: not checked).
  const std::pair<Eigen::MatrixXd, int> cases[] = {
      {StableTestMatrix(10, 3), 10}, {StableTestMatrix(7, 4), 6}, {SeedClosedLoop(), -1}};
  for (const auto& [A, paired] : cases) {
    const ModalDecomposition m = Diagonalize(A);
    const Eigen::VectorXi conjugate = ConjugateModes(m);
    ASSERT_EQ(conjugate.size(), A.rows());
    int pairs = 0;
    for (Eigen::Index k = 0; k < A.rows(); ++k) {
      const int c = conjugate[k];
      ASSERT_GE(c, 0);
      ASSERT_LT(c, A.rows());
      EXPECT_EQ(conjugate[c], k);
      if (c == k) {
        EXPECT_EQ(m.lambda[k].imag(), 0.0);
        continue;
      }
      ++pairs;
      EXPECT_NE(m.lambda[k].imag(), 0.0);
      EXPECT_EQ(m.lambda[c], std::conj(m.lambda[k]));
      EXPECT_EQ(m.V.col(c), m.V.col(k).conjugate());
    }
    if (paired >= 0) {
      EXPECT_EQ(pairs, paired);
    }
  }
  ModalDecomposition complex_only = Diagonalize(StableTestMatrix(4, 5));
  complex_only.block_start.resize(0);
  EXPECT_EQ(ConjugateModes(complex_only), Eigen::VectorXi::LinSpaced(4, 0, 3));
}

TEST(Diagonalize, DefectiveMatrixIsReportedNotReturned) {
  Eigen::MatrixXd J(3, 3);
  J << -1, 1, 0, 0, -1, 1, 0, 0, -1;  // one Jordan block
  EXPECT_THROW(Diagonalize(J), SolverError);
}

// The refined decomposition of a perturbed matrix against a fresh one of the same matrix:
// as accurate (residuals), same spectrum, same Lyapunov solutions.
void ExpectRefinementMatchesFreshDecomposition(const Eigen::MatrixXd& A, double size,
                                               unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd A1 = A + size * A.norm() * RandomMatrix(A.rows(), A.cols(), rng);
  const std::optional<ModalDecomposition> refined = RefineDiagonalization(Diagonalize(A), A1);
  ASSERT_TRUE(refined.has_value()) << "perturbation " << size;
  ExpectValidDecomposition(A1, *refined);
  const ModalDecomposition fresh = Diagonalize(A1);
  const double scale = fresh.lambda.cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    EXPECT_LT((fresh.lambda.array() - refined->lambda[k]).abs().minCoeff(), 1e-13 * scale);
  }
  const Eigen::MatrixXcd A1c = A1.cast<std::complex<double>>();
  const double fresh_residual =
      (A1c * fresh.V - fresh.V * fresh.lambda.asDiagonal()).norm() / (A1.norm() * fresh.V.norm());
  const double refined_residual =
      (A1c * refined->V - refined->V * refined->lambda.asDiagonal()).norm() /
      (A1.norm() * refined->V.norm());
  EXPECT_LT(refined_residual, std::max(10 * fresh_residual, 1e-15)) << "perturbation " << size;
  Eigen::MatrixXd C = RandomMatrix(A.rows(), A.cols(), rng);
  C = (C * C.transpose()).eval();
  const Eigen::MatrixXd X = ModalLyap(fresh, C);
  EXPECT_LT((ModalLyap(*refined, C) - X).norm(), 1e-12 * X.norm());
}

TEST(RefineDiagonalization, MatchesAFreshDecompositionOfTheNearbyMatrix) {
  // Sizes relative to ||A|| from one step's worth to several (the seed loop's modes span
  // five decades, so its eigenvectors move far more for the same relative perturbation).
  for (double size : {1e-7, 1e-10, 0.0}) {
    ExpectRefinementMatchesFreshDecomposition(StableTestMatrix(10, 6), size, 1);
    ExpectRefinementMatchesFreshDecomposition(StableTestMatrix(7, 7), size, 2);
  }
  for (double size : {1e-11, 1e-14, 0.0}) {
    ExpectRefinementMatchesFreshDecomposition(SeedClosedLoop(), size, 3);
  }
}

TEST(RefineDiagonalization, DeclinesAMatrixTooFarAway) {
  const Eigen::MatrixXd A = StableTestMatrix(10, 8);
  std::mt19937 rng(9);
  const Eigen::MatrixXd far = A + 1e-5 * A.norm() * RandomMatrix(10, 10, rng);
  EXPECT_FALSE(RefineDiagonalization(Diagonalize(A), far).has_value());
  EXPECT_TRUE(RefineDiagonalization(Diagonalize(A), far, 1e-2).has_value());  // looser bound
  EXPECT_FALSE(RefineDiagonalization(Diagonalize(A), far, 1e-2, 1).has_value());  // one step
  ModalDecomposition complex_only = Diagonalize(A);
  complex_only.T.resize(0, 0);  // the step works in the real form
  EXPECT_THROW(RefineDiagonalization(complex_only, A), std::invalid_argument);
}

// ModalLyap solves A' X + X A + C = 0, i.e. lyap(A', C) in MATLAB's convention, which SB03MD
// (Bartels–Stewart on the real Schur form) computes independently.
void ExpectModalLyapMatchesSchur(const Eigen::MatrixXd& A, bool real_form) {
  const Eigen::Index n = A.rows();
  std::mt19937 rng(static_cast<unsigned>(n));
  Eigen::MatrixXd C = RandomMatrix(n, n, rng);
  C = (C * C.transpose()).eval();
  ModalDecomposition m = Diagonalize(A);
  if (!real_form) m.T.resize(0, 0);  // forces the complex route
  const Eigen::MatrixXd X = ModalLyap(m, C);
  const Eigen::MatrixXd X_schur = Lyap(A.transpose(), C);
  EXPECT_LT((X - X_schur).norm(), 1e-10 * X_schur.norm()) << (real_form ? "real" : "complex");
  EXPECT_LT((A.transpose() * X + X * A + C).norm(),
            1e-10 * (2 * (X * A).norm() + C.norm()));
  EXPECT_EQ((X - X.transpose()).norm(), 0.0);
}

TEST(ModalLyap, RealAndComplexRoutesMatchBartelsStewart) {
  for (bool real_form : {true, false}) {
    ExpectModalLyapMatchesSchur(StableTestMatrix(10, 3), real_form);
    ExpectModalLyapMatchesSchur(StableTestMatrix(5, 4), real_form);
    ExpectModalLyapMatchesSchur(SeedClosedLoop(), real_form);
  }
}

TEST(ModalLyap, SizeMismatchIsAnArgumentError) {
  const ModalDecomposition m = Diagonalize(StableTestMatrix(4, 5));
  EXPECT_THROW(ModalLyap(m, Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace halfcar
