#include "control/riccati.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "control/preview_lqr.h"
#include "support/design_campaign.h"
#include "support/richardson.h"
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

// CareSensitivity at the Schur solution against Richardson differences of the eigenvector
// method's, along changes of each datum alone and of all of them at once. Every direction
// changes each entry by a random multiple (of order 1) of itself, so that the differences'
// step of 1e-3 is of order 1e-3 of every value: A's nonzeros; B's and R's, which change
// N = B R^-1 B'; Q on its support (Q is diagonal here), so that Q stays semidefinite either way.
// The eigenvector method's polish reaches a residual of 1e-16 where Schur's Newton steps stop
// near 1e-14: with the Schur method the differences carried up to 6e-8 of the derivative.
void ExpectCareSensitivityMatches(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                  const std::string& label) {
  using Eigen::MatrixXd;
  ASSERT_TRUE(Q.isDiagonal(0.0) && R.isDiagonal(0.0));
  const MatrixXd S = CareBySchur(A, B, Q, R).S;
  const MatrixXd R_inv = R.inverse();
  const MatrixXd Ac = A - B * R_inv * B.transpose() * S;
  const ModalDecomposition closed_loop = Diagonalize(Ac);
  CareOptions floor;
  floor.residual_tolerance = 1e-16;
  std::mt19937 rng(41);
  std::normal_distribution<double> normal;
  auto relative = [&](const MatrixXd& X) {
    MatrixXd dX(X.rows(), X.cols());
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      for (Eigen::Index i = 0; i < X.rows(); ++i) dX(i, j) = X(i, j) * normal(rng);
    }
    return dX;
  };
  // D^1/2 (E + E') D^1/2 / 2 for D diagonal >= 0: symmetric, zero outside D's support.
  auto symmetric = [&](const MatrixXd& D) {
    const MatrixXd root = D.diagonal().cwiseSqrt().asDiagonal();
    const MatrixXd E = relative(MatrixXd::Ones(D.rows(), D.cols()));
    return MatrixXd(root * (E + E.transpose()) * root / 2);
  };
  struct Direction {
    const char* name;
    MatrixXd dA, dB, dQ, dR;
  };
  const MatrixXd zA = MatrixXd::Zero(A.rows(), A.cols()), zB = MatrixXd::Zero(B.rows(), B.cols());
  const MatrixXd zR = MatrixXd::Zero(R.rows(), R.cols());
  const MatrixXd dA = relative(A), dB = relative(B), dQ = symmetric(Q), dR = symmetric(R);
  const std::vector<Direction> directions = {{"A", dA, zB, zA, zR},
                                             {"B", zA, dB, zA, zR},
                                             {"R", zA, zB, zA, dR},
                                             {"Q", zA, zB, dQ, zR},
                                             {"A, B, Q and R", dA, dB, dQ, dR}};
  for (const Direction& d : directions) {
    // N = B R^-1 B': dN = dB R^-1 B' + B R^-1 dB' - B R^-1 dR R^-1 B'.
    const MatrixXd dN = d.dB * R_inv * B.transpose() + B * R_inv * d.dB.transpose() -
                        B * R_inv * d.dR * R_inv * B.transpose();
    const MatrixXd exact = CareSensitivity(closed_loop, S, d.dA, dN, d.dQ);
    auto at = [&](double t) {
      return MatrixXd(
          CareByEigenvectors(A + t * d.dA, B + t * d.dB, Q + t * d.dQ, R + t * d.dR, floor)
              .value()
              .S);
    };
    const MatrixXd fd = testing::RichardsonAlong(at, 1e-3);
    // dS to 1e-9 of its largest entry (2e-11 the worst measured) and every entry above 1e-6 of
    // it to 1e-6 of itself (1.2e-8 measured).
    const testing::Disagreement e = testing::Compare(exact, fd, 1e-6);
    EXPECT_LT(e.on_scale, 1e-9) << label << ", along " << d.name;
    EXPECT_LT(e.on_entry, 1e-6) << label << ", along " << d.name << ": entry (" << e.row << ", "
                                << e.col << ") exact " << exact(e.row, e.col) << ", differences "
                                << fd(e.row, e.col);
    EXPECT_EQ(exact, exact.transpose()) << label << ", along " << d.name;
    // The equation it solves, the CARE differentiated, to round-off in the modal basis (6e-12
    // of its terms measured, with dear control).
    const MatrixXd SdA = S * d.dA;
    const MatrixXd residual =
        Ac.transpose() * exact + exact * Ac + SdA.transpose() + SdA - S * dN * S + d.dQ;
    const double scale =
        2 * (Ac.transpose() * exact).norm() + 2 * SdA.norm() + (S * dN * S).norm() + d.dQ.norm();
    EXPECT_LT(residual.norm(), 1e-10 * scale) << label << ", along " << d.name;
  }
}

TEST(CareSensitivity, MatchesRichardsonDifferencesOfTheRiccatiSolution) {
  const Design seed = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(seed.vehicle, {1.495, -0.091}, {1.496, -0.087});
  ExpectCareSensitivityMatches(m.A, m.G, LqrStateWeight(seed.control),
                               LqrControlWeight(seed.control), "seed");
  // Control a thousand times dearer: a slow closed loop, S of another shape.
  ExpectCareSensitivityMatches(m.A, m.G, LqrStateWeight(seed.control),
                               1e3 * LqrControlWeight(seed.control), "dear control");
  // Another vehicle, weights and coefficients (those of a fixed-point iterate).
  const Design d = testing::CampaignDesign(testing::kCampaignSeed, 231);
  const LinearHalfCar c = BuildLinearHalfCar(d.vehicle, {1.83, -1.75}, {0.9, -2.03});
  ExpectCareSensitivityMatches(c.A, c.G, LqrStateWeight(d.control), LqrControlWeight(d.control),
                               "campaign 231");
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
