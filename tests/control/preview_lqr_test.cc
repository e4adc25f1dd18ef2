#include "control/preview_lqr.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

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
