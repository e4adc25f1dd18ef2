#include "response/ride_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "response/filtered_response.h"
#include "response/iso2631_weighting.h"
#include "solver/statistical_linearization.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

struct Solved {
  Design design;
  EquivalentLinearSolution e;
  RideMetrics ride;
};

Solved Solve(Design d) {
  Solved s;
  s.design = d;
  s.e = SolveEquivalentLinearization(d);
  s.ride = ComputeRideMetrics(d.vehicle, d.road, s.e.model, s.e.gains, s.e.response, &s.e.closed_loop);
  return s;
}

Design WithPoints() {
  Design d = testing::SeedDesign();
  d.vehicle.points = {{"driver", 0.3}, {"rear_seat", -0.8}, {"front_axle", d.vehicle.front.cg_distance}};
  d.vehicle.front.rattle_space = 0.02;
  d.vehicle.rear.rattle_space = 0.03;
  return d;
}

// The variance of one output row (heave + x pitch, optionally Wk-filtered), computed as its
// own output by the spectral route: an independent route to the point values, which combine
// the covariances of heave and pitch.
double PointVariance(const Solved& s, double x, bool weighted) {
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(s.design.vehicle, s.e.gains, Ox, Or);
  const Eigen::MatrixXd ox = Ox.row(output::kHeaveAcceleration) + x * Ox.row(output::kPitchAcceleration);
  const Eigen::MatrixXd orr = Or.row(output::kHeaveAcceleration) + x * Or.row(output::kPitchAcceleration);
  const PreviewClosedLoop loop{s.e.gains.Ac, s.e.gains.N, s.e.gains.S};
  const std::vector<RoadStepHit> hits = HalfCarRoadHits(s.e.model, s.e.gains);
  const Eigen::MatrixXd g =
      weighted ? FilteredStepResponseGramian(loop, hits, ox, orr, {Iso2631Filter(Iso2631Weighting::kWk)})
               : SpectralStepResponseGramian(loop, hits, ox, orr);
  return 2.0 * M_PI * s.design.road.roughness * s.design.road.speed * g(0, 0);
}

TEST(RideMetrics, PointAccelerationsMatchTheirOwnOutputRows) {
  const Solved s = Solve(WithPoints());
  ASSERT_EQ(s.ride.points.size(), 3u);
  for (const PointComfort& p : s.ride.points) {
    EXPECT_NEAR(p.vertical_acceleration, std::sqrt(PointVariance(s, p.x, false)),
                1e-10 * p.vertical_acceleration) << p.name;
    EXPECT_NEAR(p.vertical_acceleration_weighted, std::sqrt(PointVariance(s, p.x, true)),
                1e-9 * p.vertical_acceleration_weighted) << p.name;
  }
  // The centre of gravity is the heave output itself.
  EXPECT_NEAR(s.ride.cg.vertical_acceleration, s.e.response.heave_acceleration,
              1e-12 * s.e.response.heave_acceleration);
  EXPECT_DOUBLE_EQ(s.ride.cg.vertical_acceleration_weighted, s.ride.heave_acceleration_weighted);
  // The point above the front axle moves with the body there: heave + a pitch is the front
  // body acceleration, whose rms is that of the body-velocity rate row.
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(s.design.vehicle, s.e.gains, Ox, Or);
  Eigen::MatrixXd front(1, 10), front_r(1, 10);
  front.row(0) = s.e.gains.Ac.row(state::kFrontBodyVelocity);
  front_r.row(0) = -s.e.gains.N.row(state::kFrontBodyVelocity);
  const double var = 2.0 * M_PI * s.design.road.roughness * s.design.road.speed *
                     SpectralStepResponseGramian({s.e.gains.Ac, s.e.gains.N, s.e.gains.S},
                                                 HalfCarRoadHits(s.e.model, s.e.gains), front,
                                                 front_r)(0, 0);
  EXPECT_NEAR(s.ride.points[2].vertical_acceleration, std::sqrt(var), 1e-10 * std::sqrt(var));
}

TEST(RideMetrics, TotalValueAndReactionFollowIso2631) {
  const Solved s = Solve(WithPoints());
  for (const PointComfort* p : {&s.ride.cg, &s.ride.points[0], &s.ride.points[1]}) {
    const double pitch = 0.40 * s.ride.pitch_acceleration_weighted;
    EXPECT_NEAR(p->total_value,
                std::sqrt(p->vertical_acceleration_weighted * p->vertical_acceleration_weighted + pitch * pitch),
                1e-14 * p->total_value);
    EXPECT_EQ(p->reaction, ComfortReaction(p->total_value));
    EXPECT_GT(p->total_value, p->vertical_acceleration_weighted);
  }
  // Wk passes less than it removes around the body modes (|Wk| ~ 0.5 at 1-2 Hz).
  EXPECT_LT(s.ride.heave_acceleration_weighted, s.e.response.heave_acceleration);
}

TEST(RideMetrics, RoadHoldingFromStaticAndDynamicTyreLoads) {
  const Solved s = Solve(WithPoints());
  const VehicleParameters& v = s.design.vehicle;
  // The static loads carry the whole weight, split by the lever rule.
  const double total = (v.sprung_mass + v.front.unsprung_mass + v.rear.unsprung_mass) * 9.80665;
  EXPECT_NEAR(s.ride.front_road_holding.static_load + s.ride.rear_road_holding.static_load, total,
              1e-9 * total);
  const double body_front = s.ride.front_road_holding.static_load - v.front.unsprung_mass * 9.80665;
  const double body_rear = s.ride.rear_road_holding.static_load - v.rear.unsprung_mass * 9.80665;
  EXPECT_NEAR(body_front * v.front.cg_distance, body_rear * v.rear.cg_distance, 1e-9 * total);
  const AxleRoadHolding& f = s.ride.front_road_holding;
  EXPECT_NEAR(f.dynamic_load, v.front.tyre_stiffness * s.e.response.front.tyre_deflection, 1e-9 * f.dynamic_load);
  EXPECT_DOUBLE_EQ(f.dynamic_load_coefficient, f.dynamic_load / f.static_load);
  // Phi(-1 / coefficient), against the normal tail at 2 and 3 sigma (scipy.stats.norm.cdf,
  // tests/reference/reference_values.py).
  EXPECT_NEAR(GaussianLowerTail(2.0, 1.0), 0.0227501319481792, 1e-15);
  EXPECT_NEAR(GaussianLowerTail(3.0, 1.0), 0.0013498980316301, 1e-16);
  EXPECT_NEAR(f.lift_off_probability, GaussianLowerTail(1.0 / f.dynamic_load_coefficient, 1.0), 1e-15);
}

TEST(RideMetrics, WorkingSpaceByGaussTailAndRice) {
  const Solved s = Solve(WithPoints());
  ASSERT_TRUE(s.ride.front_working_space && s.ride.rear_working_space);
  const AxleWorkingSpace& w = *s.ride.front_working_space;
  const double sigma = s.e.response.front.suspension_stroke;
  const double sigma_v = s.e.response.front.stroke_velocity;
  EXPECT_NEAR(w.exceedance_probability, std::erfc(0.02 / (sigma * std::sqrt(2.0))), 1e-15);
  // Rice: up-crossings of +s at (sigma_v / (2 pi sigma)) exp(-s^2 / (2 sigma^2)) per second,
  // as many down-crossings of -s; per km at speed V.
  const double rate = sigma_v / (2 * M_PI * sigma) * std::exp(-0.02 * 0.02 / (2 * sigma * sigma));
  EXPECT_NEAR(w.bump_stop_hits_per_km, 2 * rate / s.design.road.speed * 1000, 1e-12 * w.bump_stop_hits_per_km);
  // A process crossing zero: a sine of frequency f has sigma_rate / sigma = 2 pi f and 2 f
  // zero crossings per second, up and down (Rice's formula counts the up ones).
  EXPECT_NEAR(RiceCrossingRate(0.0, 1.0, 2 * M_PI * 3.0), 3.0, 1e-14);
  // No rattle space, no working-space entry.
  const Solved plain = Solve(testing::SeedDesign());
  EXPECT_FALSE(plain.ride.front_working_space.has_value());
  EXPECT_TRUE(plain.ride.points.empty());
}

TEST(RideMetrics, AssembledModesGiveTheSameWeightedCovariance) {
  const Solved s = Solve(WithPoints());
  const Eigen::Matrix3d fresh =
      WeightedBodyCovariance(s.design.vehicle, s.e.model, s.e.gains, s.design.road, nullptr);
  const Eigen::Matrix3d assembled =
      WeightedBodyCovariance(s.design.vehicle, s.e.model, s.e.gains, s.design.road, &s.e.closed_loop);
  EXPECT_LT((fresh - assembled).norm(), 1e-10 * fresh.norm());
}

}  // namespace
}  // namespace halfcar
