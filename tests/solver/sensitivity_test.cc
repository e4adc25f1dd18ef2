// Exact sensitivities against Richardson-extrapolated finite differences of the solver.
//
// Tolerance: elasticities (dy/dp) p / y agree to 1e-6. The reference differentiates the
// solver itself, converged to 1e-12 (relative change of the coefficients): its values carry
// errors of ~1e-12 relative, which a difference with step h = 1e-3 p turns into ~1e-9; the
// extrapolated truncation error is O(h^4) ~ 1e-12 (O(h^3) one-sided). 1e-6 leaves room for
// the conditioning of the fixed point (|I - dG/dtheta|^-1 reaches ~1e2 with strong
// hysteresis) and states what the gradients are good for: well below the 1e-6 of the central
// differences the optimizers used before, at the accuracy the fixed point itself has.
#include "solver/sensitivity.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "model/design_parameter.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// Everything the sensitivity covers, as one vector: rms (output:: order), performance
// index, the four coefficients.
Eigen::VectorXd Outputs(const EquivalentLinearSolution& s) {
  const Eigen::MatrixXd& P = s.response.covariance;
  Eigen::VectorXd y(output::kCount + 5);
  for (int i = 0; i < output::kCount; ++i) y[i] = std::sqrt(P(i, i));
  y[output::kCount] = s.response.performance_index;
  y.tail<4>() << s.front.C, s.front.K, s.rear.C, s.rear.K;
  return y;
}

Eigen::VectorXd Exact(const DesignSensitivity& s, int j) {
  Eigen::VectorXd y(output::kCount + 5);
  y.head(output::kCount) = s.rms.col(j);
  y[output::kCount] = s.performance_index[j];
  y.tail<4>() = s.coefficients.col(j);
  return y;
}

Eigen::VectorXd Solve(const Design& d) {
  LinearizationOptions tight;
  tight.tolerance = 1e-12;
  tight.max_iterations = 1000;
  return Outputs(SolveEquivalentLinearization(d, tight));
}

// Richardson extrapolation of central differences (one-sided at a lower bound of 0).
Eigen::VectorXd Reference(const Design& d, DesignParameter p) {
  const double x = ValueOf(d, p);
  auto at = [&](double value) {
    Design e = d;
    ValueOf(e, p) = value;
    return Solve(e);
  };
  if (x == 0.0) {
    const double h = 1e-4;
    const Eigen::VectorXd f0 = at(0), f1 = at(h / 2), f2 = at(h), f4 = at(2 * h);
    // Second-order one-sided differences at h and h/2, extrapolated (error O(h^3)).
    const Eigen::VectorXd Dh = (-3 * f0 + 4 * f2 - f4) / (2 * h);
    const Eigen::VectorXd Dh2 = (-3 * f0 + 4 * f1 - f2) / h;
    return (4 * Dh2 - Dh) / 3;
  }
  const double h = 1e-3 * std::abs(x);
  const Eigen::VectorXd Dh = (at(x + h) - at(x - h)) / (2 * h);
  const Eigen::VectorXd Dh2 = (at(x + h / 2) - at(x - h / 2)) / h;
  return (4 * Dh2 - Dh) / 3;
}

void ExpectSensitivitiesMatch(const Design& d, const std::string& label) {
  LinearizationOptions tight;
  tight.tolerance = 1e-12;
  tight.max_iterations = 1000;
  const EquivalentLinearSolution sol = SolveEquivalentLinearization(d, tight);
  const std::vector<DesignParameter> parameters = AllDesignParameters();
  const DesignSensitivity s = ComputeDesignSensitivity(d, sol, parameters);
  const Eigen::VectorXd y = Outputs(sol);
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const DesignParameter p = parameters[j];
    const double x = ValueOf(d, p);
    const Eigen::VectorXd exact = Exact(s, static_cast<int>(j));
    const Eigen::VectorXd fd = Reference(d, p);
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      // Elasticity (dy/dp) (p / y); parameters at 0 and outputs at 0 scale by 1.
      const double scale = (x != 0 ? std::abs(x) : 1.0) / (y[i] != 0 ? std::abs(y[i]) : 1.0);
      EXPECT_NEAR(exact[i] * scale, fd[i] * scale, 1e-6)
          << label << ": d(output " << i << ")/d(" << Describe(p) << ") exact " << exact[i]
          << " finite differences " << fd[i];
    }
  }
}

TEST(DesignSensitivity, SeedVehicle) { ExpectSensitivitiesMatch(testing::SeedDesign(), "seed"); }

TEST(DesignSensitivity, Passive) {
  Design d = testing::SeedDesign();
  d.control.law = ControlLaw::kPassive;
  ExpectSensitivitiesMatch(d, "passive");
}

TEST(DesignSensitivity, PlainLqrWithoutWheelbasePreview) {
  Design d = testing::SeedDesign(0.0);
  d.control.wheelbase_preview = false;
  ExpectSensitivitiesMatch(d, "plain LQR");
}

TEST(DesignSensitivity, PreviewDistanceAndSpeedAtZeroPreview) {
  ExpectSensitivitiesMatch(testing::SeedDesign(0.0), "P_d = 0");
}

TEST(DesignSensitivity, ExponentsOneAndAHalfAndTwo) {
  for (double n : {1.5, 2.0}) {
    Design d = testing::SeedDesign();
    d.vehicle.front.bouc_wen.n = d.vehicle.rear.bouc_wen.n = n;
    ExpectSensitivitiesMatch(d, "n = " + std::to_string(n));
  }
}

TEST(DesignSensitivity, StrongHysteresis) {
  Design d = testing::SeedDesign();
  for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
    a->bouc_wen.beta = 30;
    a->bouc_wen.gamma = 60;
    a->alpha = 0.05;
  }
  ExpectSensitivitiesMatch(d, "strong hysteresis");
}

TEST(DesignSensitivity, LowSpeedLongPreview) {
  Design d = testing::SeedDesign(10.0);
  d.road.speed = 5;
  ExpectSensitivitiesMatch(d, "V = 5 m/s, P_d = 10 m");
}

TEST(DesignSensitivity, HighGain) {
  Design d = testing::SeedDesign();
  d.control.front.control_force = d.control.rear.control_force = 1e-10;
  ExpectSensitivitiesMatch(d, "high gain");
}

}  // namespace
}  // namespace halfcar
