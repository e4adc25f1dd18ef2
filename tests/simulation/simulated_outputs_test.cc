// The output table's simulated values: every simulated row against its pooled statistic, the
// delta method against the exact propagation for the linear rows, and the counted fourth
// moment of a Gaussian response (a linear car) against the Gaussian vibration dose value.
#include "simulation/simulated_outputs.h"

#include <cmath>

#include <gtest/gtest.h>

#include "simulation/design_simulation.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

struct Simulated {
  Design design;
  DesignSimulation simulation;
  SimulatedOutputs outputs;
  double At(const std::vector<double>& v, const std::string& pointer) const {
    const std::optional<int> entry = outputs.layout->Find(pointer);
    EXPECT_TRUE(entry) << pointer;
    return entry ? v[static_cast<size_t>(outputs.layout->entries()[static_cast<size_t>(*entry)].offset)] : NAN;
  }
};

// The linear seed car (alpha = 1: its response is Gaussian) with two seats and bump stops
// near 1.5 sigma of the stroke.
const Simulated& LinearCar() {
  static const Simulated s = [] {
    Simulated r;
    r.design = testing::SeedDesign(2.0, 1.0);
    r.design.vehicle.points = {{"driver", 0.3}, {"rear_seat", -0.9}};
    r.design.vehicle.front.rattle_space = 0.012;
    r.design.vehicle.rear.rattle_space = 0.009;
    MonteCarloOptions options;
    options.realizations = 8;
    options.duration = 60;
    options.transient = 10;
    options.seed = 11;
    options.threads = 2;
    r.simulation = SimulateDesign(r.design, {}, options);
    r.outputs = SimulatedOutputValues(r.design, r.simulation.monte_carlo);
    return r;
  }();
  return s;
}

TEST(SimulatedOutputs, EachSimulatedRowIsItsPooledStatistic) {
  const Simulated& s = LinearCar();
  const MonteCarloResult& mc = s.simulation.monte_carlo;
  const RideColumns& c = mc.ride.columns;
  const auto& v = s.outputs.value;
  EXPECT_EQ(s.At(v, "/rms/front/suspension_stroke"), mc.statistics.rms(output::kFrontStroke));
  EXPECT_EQ(s.At(s.outputs.standard_error, "/rms/front/suspension_stroke"),
            mc.statistics.standard_error(output::kFrontStroke));
  EXPECT_EQ(s.At(v, "/rms/points/rear_seat/vertical_acceleration_weighted"), mc.ride.value(c.PointWeighted(1)));
  EXPECT_EQ(s.At(v, "/comfort/driver/total_value"), mc.ride.value(c.PointTotal(0)));
  EXPECT_EQ(s.At(v, "/road_holding/rear/lift_off_probability"), mc.ride.value(c.LiftOff(1)));
  EXPECT_EQ(s.At(v, "/working_space/front/exceedance_probability"), mc.ride.value(c.BeyondRattleSpace(0)));
  EXPECT_EQ(s.At(s.outputs.lower, "/working_space/rear/bump_stop_hits_per_km"),
            mc.ride.lower(c.BumpStopHitsPerKm(1)));
  // Rows simulate does not give stay NaN.
  EXPECT_TRUE(std::isnan(s.At(v, "/road_holding/front/static_load")));
  EXPECT_TRUE(std::isnan(s.At(v, "/comfort/cg/reaction")));
  EXPECT_TRUE(std::isnan(s.At(v, "/linearization/front/C_eq")));
}

TEST(SimulatedOutputs, StandardErrorsAndIntervalsFollowThroughTheFormulas) {
  const Simulated& s = LinearCar();
  const double kt = s.design.vehicle.front.tyre_stiffness;
  const double load = FrontStaticLoad(s.design.vehicle);
  const auto& o = s.outputs;
  const double tyre = s.At(o.value, "/rms/front/tyre_deflection");
  const double tyre_se = s.At(o.standard_error, "/rms/front/tyre_deflection");
  // Linear in the statistic: exact.
  EXPECT_DOUBLE_EQ(s.At(o.value, "/road_holding/front/dynamic_load"), kt * tyre);
  EXPECT_DOUBLE_EQ(s.At(o.standard_error, "/road_holding/front/dynamic_load"), kt * tyre_se);
  EXPECT_DOUBLE_EQ(s.At(o.standard_error, "/road_holding/front/dynamic_load_coefficient"),
                   kt * tyre_se / load);
  EXPECT_DOUBLE_EQ(s.At(o.upper, "/road_holding/front/dynamic_load"),
                   kt * s.At(o.upper, "/rms/front/tyre_deflection"));
  // The fourth root: se(VDV) = VDV / 4 se(m4) / m4 (delta method), the interval mapped.
  const MonteCarloResult& mc = s.simulation.monte_carlo;
  const int m4 = mc.ride.columns.WeightedFourthPower(1);
  const double T = 8 * 3600.0;
  const double vdv = s.At(o.value, "/health/driver/vibration_dose_value");
  EXPECT_NEAR(vdv, std::pow(mc.ride.value(m4) * T, 0.25), 1e-12 * vdv);
  EXPECT_NEAR(s.At(o.standard_error, "/health/driver/vibration_dose_value"),
              vdv / 4 * mc.ride.standard_error(m4) / mc.ride.value(m4), 1e-12 * vdv);
  EXPECT_NEAR(s.At(o.lower, "/health/driver/vibration_dose_value"), std::pow(mc.ride.lower(m4) * T, 0.25),
              1e-12 * vdv);
  for (const auto& e : o.layout->entries()) {
    if (!SimulatedOutputs::Simulated(e)) continue;
    const size_t i = static_cast<size_t>(e.offset);
    EXPECT_LE(o.lower[i], o.value[i]) << e.pointer;
    EXPECT_LE(o.value[i], o.upper[i]) << e.pointer;
    EXPECT_GE(o.standard_error[i], 0.0) << e.pointer;
  }
}

// A linear car's response is Gaussian: the counted fourth moment of the weighted acceleration
// must agree with 3 sigma^4 of the band-limited theory, i.e. the simulated VDV with the
// Gaussian one within its sampling error.
TEST(SimulatedOutputs, CountedVibrationDoseOfAGaussianResponseIsTheGaussianOne) {
  const Simulated& s = LinearCar();
  const DesignSimulation& sim = s.simulation;
  const OutputLayout& layout = *s.outputs.layout;
  std::vector<double> band(static_cast<size_t>(layout.value_count()), NAN);
  FillResponseOutputs(layout, s.design,
                      GaussianResponseStatistics(s.design, sim.band_limited.covariance,
                                                 sim.band_limited_weighted, 0.0),
                      kEvaluate, band);
  for (const char* place : {"cg", "driver", "rear_seat"}) {
    const std::string p = std::string("/health/") + place + "/vibration_dose_value";
    const double simulated = s.At(s.outputs.value, p), se = s.At(s.outputs.standard_error, p);
    const double gaussian = s.At(band, p);
    EXPECT_GT(se, 0.0) << p;
    EXPECT_NEAR(simulated, gaussian, 4 * se) << p << ": simulated " << simulated << " se " << se;
    // The tolerance can fail: a fourth moment 20 % off the Gaussian one (a kurtosis of 3.6
    // instead of 3) moves the VDV by 1.2^(1/4) - 1 = 4.7 %, at least twice the 4 se allowed.
    EXPECT_LT(4 * se, 0.047 * gaussian / 2) << p;
  }
}

}  // namespace
}  // namespace halfcar
