#include "control/preview_lqr.h"

#include <algorithm>
#include <memory>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "support/design_campaign.h"
#include "support/heap_leftovers.h"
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

}  // namespace
}  // namespace halfcar
