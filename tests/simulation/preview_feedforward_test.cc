// Preview feedforward response against time-domain quadrature of its kernel.
#include "simulation/preview_feedforward.h"

#include <complex>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "solver/statistical_linearization.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

using cd = std::complex<double>;

// integral_0^T -R^-1 G' e^{Ac' s} S d e^{i w s} ds by composite Simpson with 2000 panels.
Eigen::Vector2cd Quadrature(const PreviewLqrGains& g, const Eigen::VectorXd& d, double T,
                            double w) {
  const int panels = 2000;
  const double hs = T / panels;
  const Eigen::MatrixXd step = (g.Ac.transpose() * hs).exp();
  Eigen::VectorXd k = g.S * d;  // e^{Ac' s} S d at s = 0
  Eigen::Vector2cd sum = Eigen::Vector2cd::Zero();
  for (int i = 0; i <= panels; ++i) {
    const double weight = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * std::polar(1.0, w * i * hs) * (-g.preview_input * k).cast<cd>();
    k = step * k;
  }
  return sum * hs / 3.0;
}

TEST(PreviewFeedforward, MatchesQuadratureOfTheKernel) {
  const Design design = testing::SeedDesign(2.0);
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  const PreviewFeedforward ff(lin.gains, lin.model.D);
  ASSERT_TRUE(ff.previewed(0));
  ASSERT_TRUE(ff.previewed(1));
  EXPECT_DOUBLE_EQ(ff.horizon(0), 2.0 / 20);
  EXPECT_DOUBLE_EQ(ff.horizon(1), (2.0 + 1.011 + 1.803) / 20);
  for (int wheel = 0; wheel < 2; ++wheel) {
    for (double w : {0.0, 7.0, 70.0, 400.0}) {
      const Eigen::Vector2cd exact = ff.Control(wheel, w);
      const Eigen::Vector2cd quad = Quadrature(lin.gains, lin.model.D.col(wheel), ff.horizon(wheel), w);
      EXPECT_LT((exact - quad).norm(), 1e-6 * quad.norm() + 1e-9) << wheel << " " << w;
    }
  }
}

// The modal route (n terms per frequency) against the LU solve of (Ac' + i w) r = ..., over
// the road's band and beyond, for short and long previews and low and high speeds.
TEST(PreviewFeedforward, ModalRouteMatchesTheSolve) {
  for (const auto& [distance, speed] : {std::pair{0.5, 20.0}, {2.0, 20.0}, {10.0, 5.0}, {3.0, 40.0}}) {
    Design design = testing::SeedDesign(distance);
    design.road.speed = speed;
    const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
    const PreviewFeedforward ff(lin.gains, lin.model.D);
    ASSERT_TRUE(ff.uses_modes());
    for (int wheel = 0; wheel < 2; ++wheel) {
      double worst = 0;
      for (double w = 0.0; w <= 2000.0; w = w < 1 ? w + 0.01 : w * 1.05) {
        const Eigen::Vector2cd modal = ff.Control(wheel, w), solve = ff.ControlBySolve(wheel, w);
        worst = std::max(worst, (modal - solve).norm() / std::max(solve.norm(), 1e-300));
      }
      EXPECT_LT(worst, 1e-10) << distance << " m at " << speed << " m/s, wheel " << wheel;
    }
  }
}

TEST(PreviewFeedforward, NothingIsPreviewedWithoutPreview) {
  Design design = testing::SeedDesign(0.0);
  design.control.wheelbase_preview = false;
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  const PreviewFeedforward ff(lin.gains, lin.model.D);
  EXPECT_FALSE(ff.previewed(0));
  EXPECT_FALSE(ff.previewed(1));
  EXPECT_EQ(ff.Control(1, 3.0).norm(), 0.0);
  // Wheelbase preview alone: only the rear, horizon (a + b) / V.
  design.control.wheelbase_preview = true;
  const EquivalentLinearSolution lin2 = SolveEquivalentLinearization(design);
  const PreviewFeedforward ff2(lin2.gains, lin2.model.D);
  EXPECT_FALSE(ff2.previewed(0));
  EXPECT_TRUE(ff2.previewed(1));
  EXPECT_NEAR(ff2.horizon(1), 2.814 / 20, 1e-15);
}

}  // namespace
}  // namespace halfcar
