#include "solver/design_evaluation.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "response/ride_metrics.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

double At(const DesignEvaluation& e, const std::string& pointer) {
  const std::optional<int> entry = e.layout->Find(pointer);
  EXPECT_TRUE(entry) << pointer;
  return entry ? e.value(*entry) : NAN;
}

Design SeatedDesign() {
  Design d = testing::SeedDesign();
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  d.vehicle.front.rattle_space = 0.012;
  d.health.exposure_hours = 2.5;
  return d;
}

// The values against the solver's own structs, computed by the routes that existed before the
// output table (the fixed point's response, ComputeRideMetrics, the closed loop's eigenvalues).
TEST(EvaluateDesign, ValuesAreTheSolversNumbersInTheLayoutsPlaces) {
  const Design d = SeatedDesign();
  const DesignEvaluation e = EvaluateDesign(d, {});
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  const RideMetrics ride = ComputeRideMetrics(d.vehicle, d.road, s.model, s.gains, s.response);
  EXPECT_EQ(At(e, "/rms/front/tyre_deflection"), s.response.front.tyre_deflection);
  EXPECT_EQ(At(e, "/rms/rear/control_force"), s.response.rear.control_force);
  EXPECT_EQ(At(e, "/rms/body/pitch_acceleration"), s.response.pitch_acceleration);
  EXPECT_EQ(At(e, "/performance_index"), s.response.performance_index);
  EXPECT_EQ(At(e, "/linearization/rear/K_eq"), s.rear.K);
  EXPECT_EQ(At(e, "/linearization/iterations"), s.iterations);
  EXPECT_NEAR(At(e, "/rms/body/heave_acceleration_weighted"), ride.heave_acceleration_weighted,
              1e-12 * ride.heave_acceleration_weighted);
  EXPECT_NEAR(At(e, "/comfort/rear_passenger/total_value"), ride.points[1].total_value,
              1e-12 * ride.points[1].total_value);
  EXPECT_EQ(At(e, "/road_holding/rear/lift_off_probability"), ride.rear_road_holding.lift_off_probability);
  EXPECT_EQ(At(e, "/working_space/front/exceedance_probability"),
            ride.front_working_space->exceedance_probability);
  double slowest = -1e300;
  const Eigen::VectorXcd poles = s.gains.Ac.eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i) slowest = std::max(slowest, poles[i].real());
  EXPECT_EQ(At(e, "/controller/spectral_abscissa"), slowest);
  EXPECT_LT(slowest, 0.0);
  // The gain matrix row-major.
  const auto& gain = e.layout->entries()[static_cast<size_t>(*e.layout->Find("/controller/feedback_gain"))];
  EXPECT_EQ(e.values[static_cast<size_t>(gain.offset + state::kSize + 3)], s.gains.feedback(1, 3));
  // Labels as indices into their row's labels.
  const auto reaction = *e.layout->Find("/comfort/driver/reaction");
  const auto& row = e.layout->entries()[static_cast<size_t>(reaction)].declaration();
  EXPECT_EQ(row.labels[static_cast<size_t>(e.value(reaction))], ride.points[0].reaction);
}

TEST(EvaluateDesign, HealthOfTheGaussianResponseAtTheExposureTime) {
  const Design d = SeatedDesign();
  const DesignEvaluation e = EvaluateDesign(d, {});
  const double a_w = At(e, "/rms/points/driver/vertical_acceleration_weighted");
  const double T = 2.5 * 3600.0;
  EXPECT_NEAR(At(e, "/health/driver/daily_exposure"), a_w * std::sqrt(2.5 / 8.0), 1e-14);
  EXPECT_NEAR(At(e, "/health/driver/vibration_dose_value"), std::pow(3 * std::pow(a_w, 4) * T, 0.25),
              1e-12);
  EXPECT_NEAR(At(e, "/health/driver/estimated_vibration_dose_value"), 1.4 * a_w * std::pow(T, 0.25),
              1e-12);
  const double cg = At(e, "/rms/body/heave_acceleration_weighted");
  EXPECT_NEAR(At(e, "/health/cg/daily_exposure"), cg * std::sqrt(2.5 / 8.0), 1e-14);
}

TEST(EvaluateDesign, GradientRowsAreTheSensitivitysOfTheDifferentiableOutputs) {
  const Design d = testing::SeedDesign();
  const std::vector<DesignParameter> p = {{DesignField::kDamping, 0}, {DesignField::kSpeed, 0}};
  const DesignEvaluation e = EvaluateDesign(d, {}, p);
  const DesignSensitivity s = ComputeDesignSensitivity(d, e.solution, p);
  ASSERT_EQ(e.gradient.rows(), static_cast<Eigen::Index>(e.layout->differentiable().size()));
  ASSERT_EQ(e.gradient.cols(), 2);
  for (size_t r = 0; r < e.layout->differentiable().size(); ++r) {
    const auto& entry = e.layout->entries()[static_cast<size_t>(e.layout->differentiable()[r])];
    const Eigen::RowVectorXd g = e.gradient.row(static_cast<Eigen::Index>(r));
    if (entry.pointer == "/rms/rear/suspension_stroke") {
      EXPECT_EQ(g, s.rms.row(output::kRearStroke));
    } else if (entry.pointer == "/linearization/front/K_eq") {
      EXPECT_EQ(g, s.coefficients.row(1));
    } else if (entry.pointer == "/performance_index") {
      EXPECT_EQ(g, s.performance_index);
    }
  }
}

}  // namespace
}  // namespace halfcar
