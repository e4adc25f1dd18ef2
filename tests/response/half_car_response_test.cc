#include "response/half_car_response.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// docs/method.md §6: alpha = 1, passive, I = M a b decouples the half car into two quarter
// cars with sprung mass ms = M b / (a + b) (front) whose white-noise responses are known.
TEST(HalfCarResponse, DecoupledLinearPassiveCaseMatchesQuarterCarClosedForms) {
  Design d = testing::SeedDesign();
  d.control.law = ControlLaw::kPassive;
  d.vehicle.front.alpha = d.vehicle.rear.alpha = 1.0;
  const double a = d.vehicle.front.cg_distance, b = d.vehicle.rear.cg_distance;
  d.vehicle.pitch_inertia = d.vehicle.sprung_mass * a * b;
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  const HalfCarResponse r = ComputeHalfCarResponse(d.vehicle, m, g, d.control, d.road);
  const double q = 2 * M_PI * d.road.roughness * d.road.speed;
  auto check = [&](const AxleParameters& ax, double ms, const AxleRms& rms) {
    const double mu = ax.unsprung_mass, cs = ax.damping, ks = ax.stiffness, kt = ax.tyre_stiffness;
    const double Mp = ms + mu;
    const double stroke2 = q * Mp / (2 * cs);
    const double tyre2 = q / (2 * cs) *
                         (mu + cs * cs * Mp * Mp / (kt * ms * ms) +
                          ks * ks * Mp * Mp * Mp / (kt * kt * ms * ms) - 2 * ks * mu * Mp / (kt * ms));
    EXPECT_NEAR(rms.suspension_stroke, std::sqrt(stroke2), 1e-12 * std::sqrt(stroke2));
    EXPECT_NEAR(rms.tyre_deflection, std::sqrt(tyre2), 1e-12 * std::sqrt(tyre2));
    return q * (kt * cs * cs + ks * ks * Mp) / (2 * cs * ms * ms);
  };
  const double ms_f = d.vehicle.sprung_mass * b / (a + b);
  const double ms_r = d.vehicle.sprung_mass * a / (a + b);
  const double acc2_f = check(d.vehicle.front, ms_f, r.front);
  const double acc2_r = check(d.vehicle.rear, ms_r, r.rear);
  // Body acceleration above each axle, y2'' = heave + a pitch, y4'' = heave - b pitch, from
  // the covariance of (heave, pitch). (Heave itself mixes both axles, whose roads are the
  // same profile delayed, so it has no per-axle closed form.)
  namespace o = output;
  const Eigen::MatrixXd& P = r.covariance;
  const double hh = P(o::kHeaveAcceleration, o::kHeaveAcceleration);
  const double hp = P(o::kHeaveAcceleration, o::kPitchAcceleration);
  const double pp = P(o::kPitchAcceleration, o::kPitchAcceleration);
  EXPECT_NEAR(hh + 2 * a * hp + a * a * pp, acc2_f, 1e-11 * acc2_f);
  EXPECT_NEAR(hh - 2 * b * hp + b * b * pp, acc2_r, 1e-11 * acc2_r);
  EXPECT_EQ(r.front.control_force, 0.0);
}

TEST(HalfCarResponse, CovarianceIsSymmetricPositiveSemidefinite) {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  const HalfCarResponse r = ComputeHalfCarResponse(d.vehicle, m, g, d.control, d.road);
  EXPECT_LT((r.covariance - r.covariance.transpose()).norm(), 1e-15 * r.covariance.norm());
  const Eigen::VectorXd eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.covariance).eigenvalues();
  EXPECT_GT(eig.minCoeff(), -1e-12 * eig.maxCoeff());
  EXPECT_LE(std::abs(r.front_stroke.correlation), 1.0);
}

TEST(HalfCarResponse, PreviewImprovesThePerformanceIndexAndSaturates) {
  Design d = testing::SeedDesign();
  auto J = [&](double pd) {
    d.control.preview_distance = pd;
    const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
    const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
    return ComputeHalfCarResponse(d.vehicle, m, g, d.control, d.road).performance_index;
  };
  const std::vector<double> distances = {0, 1, 2, 5, 10, 20, 40};
  std::vector<double> j;
  for (double pd : distances) j.push_back(J(pd));
  // More preview never hurts the controller's own index (it is the optimal cost) ...
  for (size_t i = 1; i < j.size(); ++i) EXPECT_LT(j[i], j[i - 1]) << distances[i];
  // ... and the benefit saturates once the preview time exceeds the closed loop's memory.
  EXPECT_LT(j[5] - j[6], 1e-3 * (j[0] - j[5]));
}

}  // namespace
}  // namespace halfcar
