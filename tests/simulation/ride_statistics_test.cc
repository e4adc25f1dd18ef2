// Simulated ride measures: the discretized ISO 2631-1 filters against the standard's transfer
// functions, the counting of bump-stop hits and lift-off on known signals, and the Monte Carlo
// measures of the linear vehicle against the band-limited linear theory.
#include "simulation/ride_statistics.h"

#include <cmath>
#include <deque>
#include <vector>

#include <gtest/gtest.h>

#include "response/iso2631_weighting.h"
#include "response/ride_metrics.h"
#include "simulation/band_limited_response.h"
#include "simulation/monte_carlo.h"
#include "simulation/rms_statistics.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// Steady-state amplitude of the discretized filter driven by a sampled unit sine.
double SineAmplitude(const DiscreteFilter& d, double f) {
  const double h = d.h, w = 2 * M_PI * f;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.Phi.rows());
  const long settle = static_cast<long>(30.0 / h), periods = static_cast<long>(std::ceil(20.0 / f / h));
  double peak = 0, last = 0;
  for (long n = 0; n < settle + periods; ++n) {
    const double y = std::sin(w * n * h), next = std::sin(w * (n + 1) * h);
    if (n >= settle) peak = std::max(peak, std::abs(d.C.dot(x) + d.D * y));
    x = d.Phi * x + d.Gamma0 * y + d.Gamma1 * (next - y);
    last = y;
  }
  (void)last;
  return peak;
}

TEST(DiscreteFilter, FirstOrderHoldReproducesTheStandardsGain) {
  // At the simulation's 1 ms step the hold's error is O((w h)^2 / 12): 1e-4 at 10 Hz. The
  // peak of the sampled output also misses the true peak by up to 1 - cos(w h / 2).
  for (Iso2631Weighting k : {Iso2631Weighting::kWk, Iso2631Weighting::kWe}) {
    const DiscreteFilter d = DiscretizeFirstOrderHold(Iso2631Filter(k), 1e-3);
    for (double f : {0.5, 1.0, 2.0, 4.0, 6.3, 12.5}) {
      const double expected = std::abs(Iso2631Response(k, f));
      EXPECT_NEAR(SineAmplitude(d, f), expected, 2e-3 * expected) << ToString(k) << " " << f << " Hz";
    }
  }
}

TEST(DiscreteFilter, ExactForARampInput) {
  // w' = -a w + y with y = t: w(t) = t/a - (1 - e^{-a t}) / a^2, reached exactly by the hold.
  LinearFilter f;
  const double a = 3.0;
  f.A = Eigen::MatrixXd::Constant(1, 1, -a);
  f.B = Eigen::VectorXd::Ones(1);
  f.C = Eigen::RowVectorXd::Ones(1);
  const DiscreteFilter d = DiscretizeFirstOrderHold(f, 0.1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  for (int n = 0; n < 50; ++n) x = d.Phi * x + d.Gamma0 * (n * 0.1) + d.Gamma1 * 0.1;
  const double t = 5.0;
  EXPECT_NEAR(x(0), t / a - (1 - std::exp(-a * t)) / (a * a), 1e-14);
}

TEST(RideAccumulator, CountsHitsTimeBeyondAndLiftOffOnASine) {
  Design d = testing::SeedDesign();
  d.vehicle.front.rattle_space = 0.01;
  const double dt = 1e-4, f = 2.0, V = 20.0;
  RideAccumulator acc(d.vehicle, dt);
  const double lift = FrontStaticLoad(d.vehicle) / d.vehicle.front.tyre_stiffness;
  const long steps = static_cast<long>(10.0 / dt);
  for (long n = 0; n <= steps; ++n) {
    Eigen::Matrix<double, output::kCount, 1> o = Eigen::Matrix<double, output::kCount, 1>::Zero();
    const double s = std::sin(2 * M_PI * f * n * dt + 0.1);
    o(output::kFrontStroke) = 0.02 * s;            // beyond +-0.01 when |s| > 1/2
    o(output::kFrontTyreDeflection) = 2 * lift * s;  // lifts off when s > 1/2
    acc.Add(o, true);
  }
  const Eigen::VectorXd v = acc.Values(V);
  const RideColumns& c = acc.columns();
  EXPECT_NEAR(v(c.BeyondRattleSpace(0)), 2.0 / 3.0, 1e-3);
  EXPECT_NEAR(v(c.LiftOff(0)), 1.0 / 3.0, 1e-3);
  // 2 hits a period (+s upwards, -s downwards), 20 periods over 10 s = 200 m.
  EXPECT_NEAR(v(c.BumpStopHitsPerKm(0)), 40.0 / 0.2, 1e-6 * 200);
  EXPECT_EQ(v(c.BeyondRattleSpace(1)), 0.0);  // no rattle space at the rear: nothing counted
}

// The linear vehicle (alpha = 1): every simulated ride measure lies within sampling error of
// the band-limited linear value (4 standard errors: 20 comparisons at about 1e-4 each).
// The accumulator on Lanes fed four different signals gives each lane the bits of the
// accumulator on doubles fed that lane's signal; and with the filters' structural zeros skipped
// it agrees with the dense discretized filters (Eigen products) at any allowed time step.
TEST(RideAccumulator, LanesMatchDoublesAndTheDenseFilters) {
  Design d = testing::SeedDesign();
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  d.vehicle.front.rattle_space = 0.01;
  d.vehicle.rear.rattle_space = 0.012;
  for (double dt : {1e-4, 1e-3, 1e-2, 0.05, 0.1}) {
    const RideFilters filters(d.vehicle, dt);
    BasicRideAccumulator<Lanes> lanes(filters);
    std::deque<BasicRideAccumulator<double>> alone;
    for (int l = 0; l < kLanes; ++l) alone.emplace_back(filters);
    const DiscreteFilter wk = DiscretizeFirstOrderHold(Iso2631Filter(Iso2631Weighting::kWk), dt);
    Eigen::VectorXd wk_state = Eigen::VectorXd::Zero(8);
    double wk_sum = 0, last = 0;
    const long steps = static_cast<long>(20.0 / dt);
    for (long n = 0; n <= steps; ++n) {
      Lanes o[output::kCount] = {};
      for (int l = 0; l < kLanes; ++l) {
        const double t = n * dt, f = 0.7 + 1.3 * l;
        o[output::kHeaveAcceleration][l] = std::sin(2 * M_PI * f * t) + 0.3 * std::cos(5.1 * t * (l + 1));
        o[output::kPitchAcceleration][l] = 0.5 * std::cos(2 * M_PI * 0.9 * f * t);
        o[output::kFrontStroke][l] = 0.015 * std::sin(2 * M_PI * 1.1 * f * t);
        o[output::kRearStroke][l] = 0.013 * std::sin(2 * M_PI * 0.8 * f * t + l);
        o[output::kFrontTyreDeflection][l] = 0.004 * std::sin(2 * M_PI * f * t);
      }
      const bool kept = n >= steps / 4;
      lanes.Add(o, kept);
      for (int l = 0; l < kLanes; ++l) {
        double ol[output::kCount];
        for (int c = 0; c < output::kCount; ++c) ol[c] = o[c][l];
        alone[static_cast<size_t>(l)].Add(ol, kept);
      }
      // Lane 0's heave through the dense Wk filter.
      const double heave = o[output::kHeaveAcceleration][0];
      if (n > 0) wk_state = wk.Phi * wk_state + wk.Gamma0 * last + wk.Gamma1 * (heave - last);
      last = heave;
      if (kept) wk_sum += std::pow(wk.C.dot(wk_state), 2);
    }
    const RideColumns& c = filters.columns;
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::VectorXd a = lanes.Values(20.0, l), b = alone[static_cast<size_t>(l)].Values(20.0);
      EXPECT_TRUE(a == b) << "dt " << dt << " lane " << l;
    }
    const double dense = wk_sum / static_cast<double>(steps - steps / 4 + 1);
    EXPECT_NEAR(lanes.Values(20.0, 0)(RideColumns::kHeaveWeighted), dense, 1e-12 * dense) << dt;
    EXPECT_GT(lanes.Values(20.0, 1)(c.BumpStopHitsPerKm(0)), 0.0) << dt;
  }
}

TEST(RideStatistics, LinearVehicleAgreesWithTheBandLimitedTheory) {
  Design design = testing::SeedDesign(2.0, 1.0);
  design.vehicle.points = {{"driver", 0.3}, {"rear_seat", -0.9}};
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.realizations = 8;
  opt.duration = 60;
  opt.transient = 10;
  opt.seed = 7;
  opt.threads = 2;
  // Rattle spaces near 1.5 sigma of the stroke, so that hits are frequent enough to count.
  const HalfCarResponse probe = BandLimitedHalfCarResponse(
      design.vehicle, lin.model, lin.gains, design.control, design.road, 2 * M_PI * 100);
  design.vehicle.front.rattle_space = 1.5 * probe.front.suspension_stroke;
  design.vehicle.rear.rattle_space = 1.5 * probe.rear.suspension_stroke;
  const MonteCarloResult mc = RunMonteCarlo(design, lin, opt);
  Eigen::Matrix3d weighted;
  const HalfCarResponse band = BandLimitedHalfCarResponse(
      design.vehicle, lin.model, lin.gains, design.control, design.road, 2 * M_PI * 100, &weighted);
  const RideMetrics theory =
      RideMetricsFromCovariance(design.vehicle, design.road.speed, band.covariance, weighted);
  const RideStatistics& s = mc.ride;
  const RideColumns& c = s.columns;
  auto expect = [&](int column, double reference, const char* what) {
    EXPECT_NEAR(s.value(column), reference, 4 * s.standard_error(column))
        << what << ": simulated " << s.value(column) << " se " << s.standard_error(column)
        << " theory " << reference;
    EXPECT_GT(s.standard_error(column), 0.0) << what;
  };
  expect(RideColumns::kHeaveWeighted, theory.heave_acceleration_weighted, "Wk heave");
  expect(RideColumns::kPitchWeighted, theory.pitch_acceleration_weighted, "We pitch");
  expect(RideColumns::kCgTotal, theory.cg.total_value, "cg total value");
  for (int i = 0; i < 2; ++i) {
    expect(c.PointVertical(i), theory.points[i].vertical_acceleration, "point vertical");
    expect(c.PointWeighted(i), theory.points[i].vertical_acceleration_weighted, "point weighted");
    expect(c.PointTotal(i), theory.points[i].total_value, "point total value");
  }
  expect(c.BeyondRattleSpace(0), theory.front_working_space->exceedance_probability, "front beyond");
  expect(c.BeyondRattleSpace(1), theory.rear_working_space->exceedance_probability, "rear beyond");
  expect(c.BumpStopHitsPerKm(0), theory.front_working_space->bump_stop_hits_per_km, "front hits");
  expect(c.BumpStopHitsPerKm(1), theory.rear_working_space->bump_stop_hits_per_km, "rear hits");
  // The seed car on a class-C road does not lift a wheel: nothing is counted, nothing expected
  // (RideStatistics.LiftOffIsCountedAsOftenAsTheLinearTheorySays counts one that does).
  EXPECT_LT(theory.front_road_holding.lift_off_probability, 1e-6);
  EXPECT_EQ(s.value(c.LiftOff(0)), 0.0);
}

// A wheel that lifts off, counted. The linear vehicle (alpha = 1, linear tyre) on a road rough
// enough for a dynamic load coefficient of 0.5 at the front: its tyre deflection is a
// stationary Gaussian process whose standard deviation the band-limited theory gives exactly,
// so the fraction of time it exceeds static load / k_t has the expectation
//   P = Phi(-1 / coefficient)   (2.3 % at the front).
// Each realization's time fraction is an unbiased estimate of P; over R independent
// realizations their mean lies within t_{R-1} standard errors (the standard error from their
// scatter) of P, at level 1 - 1e-3 for both axles together (Bonferroni: 2.5e-4 a side each).
TEST(RideStatistics, LiftOffIsCountedAsOftenAsTheLinearTheorySays) {
  Design design = testing::SeedDesign(2.0, 1.0);
  const double cutoff = 2 * M_PI * 100;
  {
    const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
    const HalfCarResponse band = BandLimitedHalfCarResponse(
        design.vehicle, lin.model, lin.gains, design.control, design.road, cutoff);
    const double coefficient = design.vehicle.front.tyre_stiffness * band.front.tyre_deflection /
                               FrontStaticLoad(design.vehicle);
    // rms responses grow with the square root of the roughness.
    design.road.roughness *= std::pow(0.5 / coefficient, 2);
  }
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.realizations = 12;
  opt.duration = 65;
  opt.transient = 5;
  opt.seed = 11;
  opt.threads = 2;
  const MonteCarloResult mc = RunMonteCarlo(design, lin, opt);
  Eigen::Matrix3d weighted;
  const HalfCarResponse band = BandLimitedHalfCarResponse(
      design.vehicle, lin.model, lin.gains, design.control, design.road, cutoff, &weighted);
  const RideMetrics theory =
      RideMetricsFromCovariance(design.vehicle, design.road.speed, band.covariance, weighted);
  EXPECT_NEAR(theory.front_road_holding.dynamic_load_coefficient, 0.5, 1e-9);
  const RideStatistics& s = mc.ride;
  const double t = StudentTQuantile(1 - 1e-3 / 2, opt.realizations - 1);
  const struct {
    const char* axle;
    int column;
    double expected;
  } axles[] = {{"front", s.columns.LiftOff(0), theory.front_road_holding.lift_off_probability},
               {"rear", s.columns.LiftOff(1), theory.rear_road_holding.lift_off_probability}};
  for (const auto& a : axles) {
    SCOPED_TRACE(a.axle);
    ASSERT_GT(a.expected, 1e-3);  // wheels that do lift off, often enough to count
    EXPECT_GT(s.standard_error(a.column), 0.0);
    // The check is informative: to 15 % of the probability or better (a static deflection
    // off by 5 % moves P by 20 %).
    EXPECT_LT(t * s.standard_error(a.column), 0.15 * a.expected);
    EXPECT_NEAR(s.value(a.column), a.expected, t * s.standard_error(a.column))
        << "simulated " << s.value(a.column) << " se " << s.standard_error(a.column);
  }
}

}  // namespace
}  // namespace halfcar
