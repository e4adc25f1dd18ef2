#include "control/riccati.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "control/preview_lqr.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

TEST(Care, DoubleIntegratorHasTheAnalyticSolution) {
  Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Identity(2, 2), R(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  R << 1;
  const CareSolution sol = CareBySchur(A, B, Q, R);
  Eigen::MatrixXd S(2, 2);
  S << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  EXPECT_LT((sol.S - S).norm(), 1e-13);
  const LqrSolution lqr = Lqr(A, B, Q, R);
  EXPECT_NEAR(lqr.K(0, 0), 1.0, 1e-13);
  EXPECT_NEAR(lqr.K(0, 1), std::sqrt(3.0), 1e-13);
  for (int i = 0; i < 2; ++i) EXPECT_LT(lqr.E[i].real(), 0.0);
}

class HalfCarCare : public ::testing::Test {
 protected:
  void SetUp() override {
    const Design d = testing::SeedDesign();  // cheap control, rho = 0.5e-8
    model_ = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
    Q_ = LqrStateWeight(d.control);
    R_ = LqrControlWeight(d.control);
  }
  LinearHalfCar model_;
  Eigen::MatrixXd Q_, R_;
};

TEST_F(HalfCarCare, CheapControlRegimeMeetsResidualSymmetryDefinitenessAndStability) {
  const CareSolution sol = CareBySchur(model_.A, model_.G, Q_, R_);
  const Eigen::MatrixXd N = model_.G * R_.inverse() * model_.G.transpose();
  // Residual recomputed here, not taken from the solver.
  const Eigen::MatrixXd res =
      model_.A.transpose() * sol.S + sol.S * model_.A - sol.S * N * sol.S + Q_;
  const double scale = 2 * (sol.S * model_.A).norm() + (sol.S * N * sol.S).norm() + Q_.norm();
  EXPECT_LE(res.norm() / scale, 1e-10);
  EXPECT_LT((sol.S - sol.S.transpose()).norm(), 1e-14 * sol.S.norm());
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sol.S).eigenvalues();
  EXPECT_GT(eig.minCoeff(), 0.0);
  const Eigen::VectorXcd poles = (model_.A - N * sol.S).eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i) EXPECT_LT(poles[i].real(), 0.0);
}

TEST_F(HalfCarCare, WarmStartConvergesToTheSameSolutionInFewNewtonSteps) {
  const CareSolution cold = CareBySchur(model_.A, model_.G, Q_, R_);
  // A nearby model (as in the next fixed-point iterate).
  const LinearHalfCar next = BuildLinearHalfCar(testing::SeedDesign().vehicle, {1.4951, -0.0911},
                                                {1.4962, -0.0874});
  const CareSolution warm = CareByNewtonKleinman(next.A, next.G, Q_, R_, cold.S);
  const CareSolution ref = CareBySchur(next.A, next.G, Q_, R_);
  EXPECT_FALSE(warm.used_schur());
  EXPECT_LE(warm.newton_steps, 3);
  EXPECT_LT((warm.S - ref.S).norm(), 1e-9 * ref.S.norm());
  EXPECT_LE(warm.relative_residual, 1e-12);
}

TEST_F(HalfCarCare, NonStabilizingWarmStartFallsBackToSchur) {
  const CareSolution warm =
      CareByNewtonKleinman(model_.A, model_.G, Q_, R_, -1e6 * Eigen::MatrixXd::Identity(10, 10));
  const CareSolution cold = CareBySchur(model_.A, model_.G, Q_, R_);
  EXPECT_TRUE(warm.used_schur());
  EXPECT_LT((warm.S - cold.S).norm(), 1e-9 * cold.S.norm());
}

TEST_F(HalfCarCare, EigenvectorMethodMatchesSchur) {
  const std::optional<CareSolution> eig = CareByEigenvectors(model_.A, model_.G, Q_, R_);
  ASSERT_TRUE(eig.has_value());
  const CareSolution schur = CareBySchur(model_.A, model_.G, Q_, R_);
  EXPECT_EQ(eig->method, CareMethod::kEigenvectors);
  EXPECT_LE(eig->relative_residual, 1e-13);
  EXPECT_LT((eig->S - schur.S).norm(), 1e-10 * schur.S.norm());
  ASSERT_EQ(eig->closed_loop_poles.size(), 10);  // computed by default
  EXPECT_LT(eig->closed_loop_poles.real().maxCoeff(), 0.0);
  // The stable subspace's basis, carried to the polished closed loop, is as good a
  // decomposition of it as a fresh one.
  ASSERT_EQ(eig->closed_loop_basis.T.rows(), 10);
  const Eigen::MatrixXd N = model_.G * R_.inverse() * model_.G.transpose();
  const Eigen::MatrixXd Ac = model_.A - N * eig->S;
  const std::optional<ModalDecomposition> modes = RefineDiagonalization(eig->closed_loop_basis, Ac);
  ASSERT_TRUE(modes.has_value());
  const ModalDecomposition fresh = Diagonalize(Ac);
  auto residual = [&](const ModalDecomposition& m) {
    return (Ac.cast<std::complex<double>>() * m.V - m.V * m.lambda.asDiagonal()).norm() /
           (Ac.norm() * m.V.norm());
  };
  EXPECT_LT(residual(*modes), std::max(10 * residual(fresh), 1e-15));
  const Eigen::MatrixXd C = Q_ + eig->S * eig->S;
  const Eigen::MatrixXd X = ModalLyap(fresh, C);
  EXPECT_LT((ModalLyap(*modes, C) - X).norm(), 1e-12 * X.norm());
}

TEST_F(HalfCarCare, ChordFromTheNeighboursClosedLoopMatchesSchur) {
  const CareSolution cold = CareBySchur(model_.A, model_.G, Q_, R_);
  const Eigen::MatrixXd N = model_.G * R_.inverse() * model_.G.transpose();
  const ModalDecomposition modes = Diagonalize(model_.A - N * cold.S);
  const LinearHalfCar next = BuildLinearHalfCar(testing::SeedDesign().vehicle, {1.4951, -0.0911},
                                                {1.4962, -0.0874});
  const std::optional<CareSolution> chord = CareByChord(next.A, next.G, Q_, R_, cold.S, modes);
  ASSERT_TRUE(chord.has_value());
  const CareSolution ref = CareBySchur(next.A, next.G, Q_, R_);
  EXPECT_EQ(chord->method, CareMethod::kChord);
  EXPECT_LE(chord->chord_steps, 4);
  EXPECT_EQ(chord->newton_steps, 0);  // close enough that the basis is never refreshed
  EXPECT_LE(chord->relative_residual, 1e-13);
  EXPECT_LT((chord->S - ref.S).norm(), 1e-10 * ref.S.norm());
}

TEST_F(HalfCarCare, ChordFromAFarStartRefreshesItsBasisOrGivesUp) {
  const CareSolution ref = CareBySchur(model_.A, model_.G, Q_, R_);
  // Start from S = 0 in the passive closed loop's basis: the Riccati term is far from small.
  const ModalDecomposition passive = Diagonalize(model_.A);
  const std::optional<CareSolution> chord =
      CareByChord(model_.A, model_.G, Q_, R_, Eigen::MatrixXd::Zero(10, 10), passive);
  // From S = 0 the frozen basis contracts too slowly, so the chord refreshes it (Newton
  // steps) and still reaches the stabilizing solution.
  ASSERT_TRUE(chord.has_value());
  EXPECT_GT(chord->newton_steps, 0);
  EXPECT_LT((chord->S - ref.S).norm(), 1e-10 * ref.S.norm());
  EXPECT_LE(chord->relative_residual, 1e-13);
  // An unstable "closed loop" basis with a non-stabilizing start cannot reach it: the chord
  // must give up (the caller then falls back to Newton–Kleinman), never return a wrong S.
  const std::optional<CareSolution> bad = CareByChord(
      model_.A, model_.G, Q_, R_, -1e6 * Eigen::MatrixXd::Identity(10, 10), passive);
  EXPECT_FALSE(bad.has_value());
}

TEST(Care, UnstabilizableSystemIsReported) {
  Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Identity(2, 2), R(1, 1);
  A << 1, 0, 0, -1;  // unstable mode x1 not reachable from u
  B << 0, 1;
  R << 1;
  try {
    CareBySchur(A, B, Q, R);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("no stabilizing solution"), std::string::npos)
        << e.what();
  }
}

TEST(Care, IndefiniteControlWeightIsReported) {
  Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2), B(2, 1), R(1, 1);
  B << 0, 1;
  R << -1;
  EXPECT_THROW(CareBySchur(A, B, Eigen::MatrixXd::Identity(2, 2), R), SolverError);
}

}  // namespace
}  // namespace halfcar
