#include "control/preview_lqr.h"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "control/lyapunov.h"
#include "model/design_parameter.h"
#include "support/design_campaign.h"
#include "support/heap_leftovers.h"
#include "support/richardson.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

TEST(PreviewLqr, HorizonsFollowPreviewDistanceWheelbaseAndSpeed) {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, 20.0);
  EXPECT_DOUBLE_EQ(g.front_horizon, 2.0 / 20.0);
  EXPECT_DOUBLE_EQ(g.rear_horizon, (2.0 + 1.011 + 1.803) / 20.0);
  EXPECT_TRUE(g.rear_previewed);
  // K = R^-1 G' S and Ac = A - G K.
  const Eigen::MatrixXd R = LqrControlWeight(d.control);
  EXPECT_LT((g.feedback - R.inverse() * m.G.transpose() * g.S).norm(), 1e-9 * g.feedback.norm());
  EXPECT_LT((g.Ac - (m.A - m.G * g.feedback)).norm(), 1e-9 * g.Ac.norm());
}

// A warm start too far for the chord (control a thousand times dearer) is solved cold by the
// eigenvector method, not by Newton–Kleinman from the far start; the solution is the Schur
// method's (SLICOT SB02MD).
TEST(PreviewLqr, FarWarmStartIsSolvedColdByEigenvectors) {
  const Design d = testing::SeedDesign();
  ControlParameters dear = d.control;
  dear.front.control_force *= 1e3;
  dear.rear.control_force *= 1e3;
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  const PreviewLqrGains start = DesignPreviewLqr(m, d.vehicle, dear, 20.0);
  const ModalDecomposition start_modes = Diagonalize(start.Ac);
  const PreviewLqrGains g =
      DesignPreviewLqr(m, d.vehicle, d.control, 20.0, &start.S, {}, &start_modes);
  EXPECT_EQ(g.care.method, CareMethod::kEigenvectors) << ToString(g.care.method);
  EXPECT_LE(g.care.relative_residual, 1e-13);
  const CareSolution schur =
      CareBySchur(m.A, m.G, LqrStateWeight(d.control), LqrControlWeight(d.control));
  EXPECT_LT((g.S - schur.S).norm(), 1e-10 * schur.S.norm());
}

// The same Newton–Kleinman solve (SLICOT SB03MD) gives the same bits wherever the heap puts
// its matrices. Without the aligned staging of control/slicot.cc this one, the second
// iterate of campaign design 231 warm-started from the first, gave one of two results,
// depending on what had been allocated before.
TEST(PreviewLqr, NewtonKleinmanGivesTheSameBitsWhereverItsDataSit) {
  const Design d = testing::CampaignDesign(testing::kCampaignSeed, 231);
  ASSERT_EQ(d.control.law, ControlLaw::kPreviewLqr);
  const BoucWenParameters& f = d.vehicle.front.bouc_wen;
  const BoucWenParameters& r = d.vehicle.rear.bouc_wen;
  // The fixed point's start (C = A, K = -0.1 A) and, to the bit, its second iterate.
  const LinearHalfCar start = BuildLinearHalfCar(d.vehicle, {f.A, -std::max(0.1 * f.A, 1e-3)},
                                                 {r.A, -std::max(0.1 * r.A, 1e-3)});
  const PreviewLqrGains warm = DesignPreviewLqr(start, d.vehicle, d.control, d.road.speed);
  const LinearHalfCar m =
      BuildLinearHalfCar(d.vehicle, {0x1.d4f541cd0c78ap+0, -0x1.bfb16887d625fp+0},
                         {0x1.cd61965df752ep-1, -0x1.033fd0863942fp+1});
  // No closed loop given: Newton–Kleinman from the warm start, not the chord.
  const PreviewLqrGains first = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed, &warm.S);
  ASSERT_EQ(first.care.method, CareMethod::kNewtonKleinman);
  std::vector<std::unique_ptr<char[]>> shifts;
  for (int k = 0; k < 40; ++k) {
    shifts.push_back(std::make_unique<char[]>(8 + 16 * (k % 5)));  // moves what comes next
    if (k % 3 == 0) testing::LeaveHeapHolding(2.0);
    const PreviewLqrGains again = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed, &warm.S);
    ASSERT_EQ(again.S, first.S) << "solve " << k;
  }
}

// A seed design whose controller weighs the body's accelerations (docs/method.md §3).
ControlParameters ComfortControl(double heave, double pitch) {
  ControlParameters c = testing::SeedDesign().control;
  c.body = {heave, pitch};
  return c;
}

// The cost of a gain by an independent route: for u = -K x the closed loop's cost matrix
// P_K solves Ac' P + P Ac + [I; -K]' [Q M; M' R] [I; -K] = 0, and the optimal gain's P_K is the
// CARE's S (x0' S x0 is the optimal cost from x0).
Eigen::MatrixXd CostOfGain(const LinearHalfCar& m, const LqrCost& c, const Eigen::MatrixXd& K) {
  const Eigen::MatrixXd Ac = m.A - m.G * K;
  const Eigen::MatrixXd weight =
      c.Q - c.M * K - K.transpose() * c.M.transpose() + K.transpose() * c.R * K;
  return Lyap(Ac.transpose(), 0.5 * (weight + weight.transpose()));
}

TEST(PreviewLqr, BodyAccelerationRowsAreTheStateDerivativesHeaveAndPitch) {
  // a = Ca x + Da u against the model's own x' = A x + G u at random x, u, combined as
  // BodyAccelerations does for the simulation.
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  const BodyAccelerationMap a = BodyAccelerationRows(m, d.vehicle);
  std::srand(7);
  for (int k = 0; k < 5; ++k) {
    const StateVector x = StateVector::Random();
    const Eigen::Vector2d u = 1e3 * Eigen::Vector2d::Random();
    const StateVector dx = m.A * x + m.G * u;
    const Eigen::Vector2d expected = BodyAccelerations(
        d.vehicle, dx[state::kFrontBodyVelocity], dx[state::kRearBodyVelocity]);
    EXPECT_LT((a.C * x + a.D * u - expected).norm(), 1e-12 * expected.norm());
  }
}

TEST(PreviewLqr, AccelerationWeightsSolveTheCrossTermRiccatiEquation) {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  for (const auto& [heave, pitch] : {std::pair{3e-2, 0.0}, {0.0, 1e-2}, {3e-2, 1e-2}, {3.0, 1.0}}) {
    const ControlParameters c = ComfortControl(heave, pitch);
    const LqrCost cost = LqrCostWeights(m, d.vehicle, c);
    const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, c, 20.0);
    const Eigen::MatrixXd& S = g.S;
    // A'S + SA - (SG + M) R^-1 (G'S + M') + Q = 0, the equation with the cross term itself.
    const Eigen::MatrixXd SGM = S * m.G + cost.M;
    const Eigen::MatrixXd residual = m.A.transpose() * S + S * m.A -
                                     SGM * cost.R.llt().solve(SGM.transpose()) + cost.Q;
    const double scale = (m.A.transpose() * S).norm() + cost.Q.norm();
    EXPECT_LT(residual.norm(), 1e-11 * scale) << heave << " " << pitch;
    EXPECT_LT((S - S.transpose()).norm(), 1e-14 * S.norm());
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().minCoeff(),
              -1e-12 * S.norm());
    EXPECT_LT((g.feedback - cost.R.llt().solve(SGM.transpose())).norm(), 1e-10 * g.feedback.norm());
    EXPECT_LT((g.preview_input - cost.R.llt().solve(m.G.transpose())).norm(),
              1e-12 * g.preview_input.norm());
    EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(g.Ac).eigenvalues().real().maxCoeff(), 0.0);
    // The gain's cost is S, and no nearby gain costs less (u = -K x is optimal).
    const Eigen::MatrixXd PK = CostOfGain(m, cost, g.feedback);
    EXPECT_LT((PK - S).norm(), 1e-8 * S.norm()) << heave << " " << pitch;
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < state::kSize; ++j) {
        Eigen::MatrixXd K = g.feedback;
        K(i, j) += 1e-3 * (std::abs(K(i, j)) + 1e-3 * g.feedback.norm());
        EXPECT_GT(CostOfGain(m, cost, K).trace(), PK.trace()) << i << " " << j;
      }
    }
  }
}

// Every Riccati route solves the cross-weighted problem: cold (eigenvectors, falling back to
// Schur), warm by the chord in a nearby closed loop's modes, warm by Newton–Kleinman.
TEST(PreviewLqr, EveryRiccatiRouteGivesTheAccelerationWeightedSolution) {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  const ControlParameters c = ComfortControl(3e-2, 1e-2);
  const PreviewLqrGains cold = DesignPreviewLqr(m, d.vehicle, c, 20.0);
  EXPECT_EQ(cold.care.method, CareMethod::kEigenvectors) << ToString(cold.care.method);
  // Schur on the folded data (A - G R^-1 M', Q - M R^-1 M').
  const LqrCost cost = LqrCostWeights(m, d.vehicle, c);
  const Eigen::MatrixXd X = cost.R.llt().solve(cost.M.transpose());
  const Eigen::MatrixXd Qs = cost.Q - cost.M * X;
  const CareSolution schur = CareBySchur(m.A - m.G * X, m.G, 0.5 * (Qs + Qs.transpose()), cost.R);
  EXPECT_LT((cold.S - schur.S).norm(), 1e-10 * schur.S.norm());
  // Warm from a nearby design (10 % more heave weight).
  const PreviewLqrGains near = DesignPreviewLqr(m, d.vehicle, ComfortControl(3.3e-2, 1e-2), 20.0);
  const ModalDecomposition near_modes = Diagonalize(near.Ac);
  const PreviewLqrGains chord = DesignPreviewLqr(m, d.vehicle, c, 20.0, &near.S, {}, &near_modes);
  EXPECT_EQ(chord.care.method, CareMethod::kChord) << ToString(chord.care.method);
  const PreviewLqrGains newton = DesignPreviewLqr(m, d.vehicle, c, 20.0, &near.S);
  EXPECT_EQ(newton.care.method, CareMethod::kNewtonKleinman) << ToString(newton.care.method);
  for (const PreviewLqrGains* g : {&chord, &newton}) {
    EXPECT_LT((g->S - schur.S).norm(), 1e-10 * schur.S.norm()) << ToString(g->care.method);
    EXPECT_LT((g->feedback - cold.feedback).norm(), 1e-10 * cold.feedback.norm());
  }
}

TEST(PreviewLqr, PassiveLawHasNoGains) {
  Design d = testing::SeedDesign();
  d.control.law = ControlLaw::kPassive;
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, 20.0);
  EXPECT_FALSE(g.active);
  EXPECT_EQ(g.feedback.norm(), 0.0);
  EXPECT_EQ((g.Ac - m.A).norm(), 0.0);
  EXPECT_DOUBLE_EQ(g.rear_horizon, (1.011 + 1.803) / 20.0);
}

// The controller as one value for the differences, 10 x 35: [S Ac N K' P' (T1, T2)], and the
// blocks compared one by one, each on its own scale.
struct ControllerBlock {
  const char* name;
  int col, cols;
};
constexpr ControllerBlock kControllerBlocks[] = {
    {"S", 0, 10},        {"Ac", 10, 10},           {"N", 20, 10},
    {"feedback", 30, 2}, {"preview input", 32, 2}, {"horizons", 34, 1}};

Eigen::MatrixXd Controller(const Eigen::MatrixXd& S, const Eigen::MatrixXd& Ac,
                           const Eigen::MatrixXd& N, const Eigen::MatrixXd& feedback,
                           const Eigen::MatrixXd& preview_input, double T1, double T2) {
  Eigen::MatrixXd x(state::kSize, 35);
  x << S, Ac, N, feedback.transpose(), preview_input.transpose(), Eigen::VectorXd::Zero(10);
  x(0, 34) = T1;
  x(1, 34) = T2;
  return x;
}

// DifferentiatePreviewLqr against Richardson differences of DesignPreviewLqr on the model of
// the moved design (BuildLinearHalfCar), with the model's tangent from
// BuildLinearHalfCarTangent as the sensitivities form it. Along every design field (the
// vehicle's fields change the model and, through the cg distances, the rear horizon and the
// acceleration rows; speed and preview distance the horizons; the weights the cost; the
// Bouc–Wen law and the road nothing at fixed coefficients) and along each coefficient.
void ExpectControllerTangentMatches(const Design& d, const LinearizedHysteresis& front,
                                    const LinearizedHysteresis& rear, const std::string& label) {
  const LinearHalfCar model = BuildLinearHalfCar(d.vehicle, front, rear);
  const PreviewLqrGains gains = DesignPreviewLqr(model, d.vehicle, d.control, d.road.speed);
  const ModalDecomposition closed_loop = Diagonalize(gains.Ac);
  auto exact = [&](const Design& dd, const LinearizedHysteresis& dfront,
                   const LinearizedHysteresis& drear) {
    const LinearHalfCarTangent dmodel =
        BuildLinearHalfCarTangent(d.vehicle, dd.vehicle, dfront, drear);
    const PreviewLqrTangent t =
        DifferentiatePreviewLqr(model, dmodel, d.vehicle, dd.vehicle, d.control, dd.control,
                                d.road.speed, dd.road.speed, gains, closed_loop);
    return Controller(t.dS, t.dAc, t.dN, t.dfeedback, t.dpreview_input, t.dfront_horizon,
                      t.drear_horizon);
  };
  // The reference's Riccati solves run to the round-off floor: at the default residual
  // tolerance, 1e-13, S's error at the moved designs comes to 2e-7 of a derivative that is
  // small against S (elasticity 2e-3 along campaign 231's rear unsprung mass).
  CareOptions floor;
  floor.residual_tolerance = 1e-16;
  auto design = [&](const Design& e, const LinearizedHysteresis& f, const LinearizedHysteresis& r) {
    const PreviewLqrGains g = DesignPreviewLqr(BuildLinearHalfCar(e.vehicle, f, r), e.vehicle,
                                               e.control, e.road.speed, nullptr, floor);
    return Controller(g.S, g.Ac, g.N, g.feedback, g.preview_input, g.front_horizon, g.rear_horizon);
  };
  // Each block on its own scale to 1e-7 (1.8e-9 the worst measured, along the coefficients K),
  // and every entry above 1e-4 of it to 1e-4 of itself (4e-6 measured; below that the
  // differences' rounding, up to 2e-9 of the scale, is too large a share of an entry).
  auto expect = [&](const Eigen::MatrixXd& x, const Eigen::MatrixXd& fd, const std::string& along) {
    for (const ControllerBlock& b : kControllerBlocks) {
      const testing::Disagreement e =
          testing::Compare(x.middleCols(b.col, b.cols), fd.middleCols(b.col, b.cols), 1e-4);
      EXPECT_LT(e.on_scale, 1e-7) << label << ": d " << b.name << " along " << along;
      EXPECT_LT(e.on_entry, 1e-4) << label << ": d " << b.name << " along " << along << ", entry ("
                                  << e.row << ", " << e.col << ") exact " << x(e.row, b.col + e.col)
                                  << ", differences " << fd(e.row, b.col + e.col);
    }
  };
  for (const DesignParameter p : AllDesignParameters()) {
    const Eigen::MatrixXd fd = testing::RichardsonDerivative(
        d, p, testing::ScaleAtZero(d, p), [&](const Design& e) { return design(e, front, rear); });
    expect(exact(UnitDesignTangent(p), {0, 0}, {0, 0}), fd, Describe(p));
  }
  const char* names[4] = {"C_f", "K_f", "C_r", "K_r"};
  const double theta[4] = {front.C, front.K, rear.C, rear.K};
  for (int k = 0; k < 4; ++k) {
    double u[4] = {0, 0, 0, 0};
    u[k] = 1;
    auto at = [&](double t) {
      double x[4] = {theta[0], theta[1], theta[2], theta[3]};
      x[k] += t;
      return design(d, {x[0], x[1]}, {x[2], x[3]});
    };
    expect(exact(ZeroDesignTangent(), {u[0], u[1]}, {u[2], u[3]}),
           testing::RichardsonAlong(at, 1e-3 * std::abs(theta[k])), names[k]);
  }
}

TEST(DifferentiatePreviewLqr, MatchesRichardsonDifferencesOnTheSeedVehicle) {
  ExpectControllerTangentMatches(testing::SeedDesign(), {1.495, -0.091}, {1.496, -0.087}, "seed");
}

TEST(DifferentiatePreviewLqr, MatchesRichardsonDifferencesWithAccelerationWeights) {
  // The cross-term route (R and M of the body-acceleration rows, which move with the model).
  Design d = testing::SeedDesign();
  d.control.body = {3e-2, 1e-2};
  ExpectControllerTangentMatches(d, {1.495, -0.091}, {1.496, -0.087}, "acceleration weighted");
}

TEST(DifferentiatePreviewLqr, MatchesRichardsonDifferencesWithoutPreview) {
  // P_d = 0 without wheelbase preview: along the preview distance both the derivative and the
  // differences are one-sided.
  Design d = testing::SeedDesign(0.0);
  d.control.wheelbase_preview = false;
  ExpectControllerTangentMatches(d, {1.495, -0.091}, {1.496, -0.087}, "no preview");
}

TEST(DifferentiatePreviewLqr, MatchesRichardsonDifferencesOnACampaignDesign) {
  const Design d = testing::CampaignDesign(testing::kCampaignSeed, 231);
  ASSERT_EQ(d.control.law, ControlLaw::kPreviewLqr);
  ExpectControllerTangentMatches(d, {1.83, -1.75}, {0.9, -2.03}, "campaign 231");
  Design weighted = d;
  weighted.control.body = {1e-2, 3e-2};
  ExpectControllerTangentMatches(weighted, {1.83, -1.75}, {0.9, -2.03},
                                 "campaign 231, acceleration weighted");
}

TEST(DifferentiatePreviewLqr, MatchesRichardsonDifferencesForThePassiveLaw) {
  // Only the open loop and the rear horizon change.
  Design d = testing::SeedDesign();
  d.control.law = ControlLaw::kPassive;
  ExpectControllerTangentMatches(d, {1.495, -0.091}, {1.496, -0.087}, "passive");
}

}  // namespace
}  // namespace halfcar
