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

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "model/design_parameter.h"
#include "model/iso8608_road_class.h"
#include "response/ride_metrics.h"
#include "support/richardson.h"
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

Eigen::VectorXd Reference(const Design& d, DesignParameter p) {
  return testing::RichardsonDerivative(d, p, testing::ScaleAtZero(d, p), Solve);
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
      // Elasticity (dy/dp) (p / y); parameters at 0 scale by their ScaleAtZero, outputs at 0
      // by 1.
      const double scale =
          (x != 0 ? std::abs(x) : testing::ScaleAtZero(d, p)) / (y[i] != 0 ? std::abs(y[i]) : 1.0);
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

// A controller that weighs the body's accelerations (the cross-term CARE, docs/method.md §3):
// every derivative, those along both acceleration weights included, on the general route.
TEST(DesignSensitivity, AccelerationWeightedController) {
  Design d = testing::SeedDesign();
  d.control.body = {3e-2, 1e-2};
  ExpectSensitivitiesMatch(d, "heave and pitch weighted");
}

TEST(DesignSensitivity, HeaveWeightedStrongHysteresisWithoutPreview) {
  Design d = testing::SeedDesign(0.0);
  d.control.body = {0.1, 0.0};
  for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
    a->bouc_wen.beta = 30;
    a->bouc_wen.gamma = 60;
    a->alpha = 0.05;
  }
  ExpectSensitivitiesMatch(d, "heave weighted, strong hysteresis, P_d = 0");
}

// ---------------------------------------------------------------------------------------
// The weighted body covariance W (Wk heave, Wk pitch, We pitch) against Richardson
// differences of the full solver's W, entry by entry. Each entry is compared as an elasticity
// on its own scale, (dW_ab/dp) p / sqrt(W_aa W_bb), to 1e-6 of itself plus 1e-9: the
// reference's own error (the fixed point to 1e-12, differences over 1e-3 p) is about 1e-9,
// and a derivative smaller than that cannot be told from zero by differences. A wrong sign
// fails wherever the derivative exceeds that floor.

Eigen::Matrix3d SolveWeighted(const Design& d) {
  LinearizationOptions tight;
  tight.tolerance = 1e-12;
  tight.max_iterations = 1000;
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d, tight);
  return WeightedBodyCovariance(d.vehicle, s.model, s.gains, d.road, &s.closed_loop);
}

Eigen::Matrix3d WeightedReference(const Design& d, DesignParameter p) {
  return testing::RichardsonDerivative(d, p, testing::ScaleAtZero(d, p), SolveWeighted);
}

void ExpectWeightedSensitivitiesMatch(const Design& d, const std::string& label) {
  LinearizationOptions tight;
  tight.tolerance = 1e-12;
  tight.max_iterations = 1000;
  const EquivalentLinearSolution sol = SolveEquivalentLinearization(d, tight);
  const std::vector<DesignParameter> parameters = AllDesignParameters();
  SensitivityOptions with_weighted;
  with_weighted.weighted_covariance = true;
  const DesignSensitivity s = ComputeDesignSensitivity(d, sol, parameters, with_weighted);
  const Eigen::Matrix3d W = WeightedBodyCovariance(d.vehicle, sol.model, sol.gains, d.road, &sol.closed_loop);
  // The value the sensitivities carry is WeightedBodyCovariance's, bit for bit.
  EXPECT_TRUE((s.weighted_covariance_value.array() == W.array()).all()) << label;
  ASSERT_EQ(s.weighted_covariance.size(), parameters.size());
  double worst = 0, worst_small = 0;  // relative where |elasticity| >= 1e-4, absolute below
  int checked = 0;
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const DesignParameter p = parameters[j];
    const double x = ValueOf(d, p);
    const Eigen::Matrix3d fd = WeightedReference(d, p);
    const Eigen::Matrix3d& exact = s.weighted_covariance[j];
    EXPECT_LT((exact - exact.transpose()).norm(), 1e-14 * exact.norm() + 1e-300) << label;
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) {
        const double scale =
            (x != 0 ? std::abs(x) : testing::ScaleAtZero(d, p)) / std::sqrt(W(a, a) * W(b, b));
        const double e_exact = exact(a, b) * scale, e_fd = fd(a, b) * scale;
        const double error = std::abs(e_exact - e_fd);
        if (std::abs(e_fd) >= 1e-4) {
          worst = std::max(worst, error / std::abs(e_fd));
        } else {
          worst_small = std::max(worst_small, error);
        }
        ++checked;
        EXPECT_LE(error, 1e-6 * std::abs(e_fd) + 1e-9)
            << label << ": d W(" << a << ", " << b << ")/d(" << Describe(p) << ") exact "
            << exact(a, b) << " finite differences " << fd(a, b) << " (elasticities " << e_exact
            << ", " << e_fd << ")";
      }
    }
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.2e", worst);
  ::testing::Test::RecordProperty("worst_relative_error", text);
  std::snprintf(text, sizeof text, "%.2e", worst_small);
  ::testing::Test::RecordProperty("worst_error_of_small_elasticities", text);
  ::testing::Test::RecordProperty("entries_checked", checked);
}

Design WithPointsAndRattleSpaces(Design d) {
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  d.vehicle.front.rattle_space = 0.03;
  d.vehicle.rear.rattle_space = 0.022;
  return d;
}

TEST(WeightedCovarianceSensitivity, AccelerationWeightedControllerOnAClassERoad) {
  Design d = WithPointsAndRattleSpaces(testing::SeedDesign());
  d.control.body = {3e-2, 1e-2};
  d.road.roughness = *Iso8608Roughness("E");
  ExpectWeightedSensitivitiesMatch(d, "heave and pitch weighted, class E");
}

TEST(WeightedCovarianceSensitivity, SeedVehicleActiveAndPassive) {
  ExpectWeightedSensitivitiesMatch(testing::SeedDesign(), "seed");
  Design passive = testing::SeedDesign();
  passive.control.law = ControlLaw::kPassive;
  ExpectWeightedSensitivitiesMatch(passive, "passive");
}

TEST(WeightedCovarianceSensitivity, PointsOnClassCAndERoadsWithAndWithoutPreview) {
  Design c = WithPointsAndRattleSpaces(testing::SeedDesign(0.0));
  c.road.roughness = *Iso8608Roughness("C");
  c.road.speed = 25;
  ExpectWeightedSensitivitiesMatch(c, "points, class C, P_d = 0");
  Design e = WithPointsAndRattleSpaces(testing::SeedDesign(3.0));
  e.road.roughness = *Iso8608Roughness("E");
  ExpectWeightedSensitivitiesMatch(e, "points, class E, P_d = 3 m");
}

TEST(WeightedCovarianceSensitivity, StrongHysteresisWithExponentsTwoAndThree) {
  for (double n : {2.0, 3.0}) {
    Design d = testing::SeedDesign();
    for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
      a->bouc_wen.beta = 30;
      a->bouc_wen.gamma = 60;
      a->bouc_wen.n = n;
      a->alpha = 0.05;
    }
    d.road.roughness = *Iso8608Roughness(n == 2.0 ? "C" : "E");
    ExpectWeightedSensitivitiesMatch(d, "strong hysteresis, n = " + std::to_string(n));
  }
}

TEST(WeightedCovarianceSensitivity, PassiveOnClassERoadAtLowSpeed) {
  Design d = WithPointsAndRattleSpaces(testing::SeedDesign(0.0));
  d.control.law = ControlLaw::kPassive;
  d.road.roughness = *Iso8608Roughness("E");
  d.road.speed = 8;
  ExpectWeightedSensitivitiesMatch(d, "passive, class E, 8 m/s");
}

// ---------------------------------------------------------------------------------------
// The reduced route: gradients of a few scalars y_k from seeds on P and W, by the forward
// mode and by the adjoint, against the full forward route's dP/dp and dW/dp contracted with
// the same seeds, to round-off (1e-10 of the sum of the contracted terms' magnitudes).

std::vector<CovarianceSeed> SampleSeeds(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  std::vector<CovarianceSeed> seeds(4);
  // A variance (heave), a covariance (front stroke with its velocity), W's Wk heave alone,
  // and a dense mixture of both.
  seeds[0].covariance(output::kHeaveAcceleration, output::kHeaveAcceleration) = 1.0;
  seeds[1].covariance(output::kFrontStroke, output::kFrontStrokeVelocity) = 0.5;
  seeds[1].covariance(output::kFrontStrokeVelocity, output::kFrontStroke) = 0.5;
  seeds[2].weighted_covariance(weighted::kHeaveWk, weighted::kHeaveWk) = 1.0;
  for (int a = 0; a < output::kCount; ++a) {
    for (int b = 0; b <= a; ++b) seeds[3].covariance(a, b) = seeds[3].covariance(b, a) = normal(rng);
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b <= a; ++b) seeds[3].weighted_covariance(a, b) = seeds[3].weighted_covariance(b, a) = normal(rng);
  }
  return seeds;
}

void ExpectReducedRoutesMatchTheFullRoute(const Design& d, const std::string& label) {
  const EquivalentLinearSolution sol = SolveEquivalentLinearization(d);
  std::mt19937 rng(20261224);
  const std::vector<CovarianceSeed> seeds = SampleSeeds(rng);
  const std::vector<DesignParameter> parameters = AllDesignParameters();
  SensitivityOptions with_weighted;
  with_weighted.weighted_covariance = true;
  const DesignSensitivity full = ComputeDesignSensitivity(d, sol, parameters, with_weighted);
  const Eigen::MatrixXd& P = sol.response.covariance;
  const Eigen::Matrix3d& W = full.weighted_covariance_value;
  for (SensitivityRoute route : {SensitivityRoute::kForward, SensitivityRoute::kAdjoint}) {
    ReducedSensitivityOptions options;
    options.route = route;
    options.performance_index = true;
    const ReducedSensitivity r = ComputeReducedSensitivity(d, sol, parameters, seeds, options);
    const std::string where = label + ", " + ToString(route);
    ASSERT_EQ(r.route, route);
    ASSERT_EQ(r.gradient.rows(), static_cast<Eigen::Index>(seeds.size()));
    ASSERT_EQ(r.gradient.cols(), static_cast<Eigen::Index>(parameters.size()));
    for (std::size_t j = 0; j < parameters.size(); ++j) {
      const Eigen::Index col = static_cast<Eigen::Index>(j);
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        const double expected = seeds[k].covariance.cwiseProduct(full.covariance[j]).sum() +
                                seeds[k].weighted_covariance.cwiseProduct(full.weighted_covariance[j]).sum();
        // The contracted terms' sizes, each at least its entry's own scale sqrt(P_aa P_bb) / p:
        // a covariance that vanishes (E[s s'] of a stationary s) has a derivative of
        // round-off only, which neither route can resolve below that.
        const double x = std::abs(ValueOf(d, parameters[j])) > 0 ? std::abs(ValueOf(d, parameters[j])) : 1.0;
        double scale = 0;
        for (int a = 0; a < output::kCount; ++a) {
          for (int b = 0; b < output::kCount; ++b) {
            scale += std::abs(seeds[k].covariance(a, b)) *
                     (std::abs(full.covariance[j](a, b)) + std::sqrt(P(a, a) * P(b, b)) / x);
          }
        }
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) {
            scale += std::abs(seeds[k].weighted_covariance(a, b)) *
                     (std::abs(full.weighted_covariance[j](a, b)) + std::sqrt(W(a, a) * W(b, b)) / x);
          }
        }
        EXPECT_NEAR(r.gradient(static_cast<Eigen::Index>(k), col), expected, 1e-10 * scale + 1e-300)
            << where << ": seed " << k << ", " << Describe(parameters[j]);
      }
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(r.coefficients(i, col), full.coefficients(i, col),
                    1e-10 * full.coefficients.row(i).cwiseAbs().maxCoeff())
            << where << ": coefficient " << i << ", " << Describe(parameters[j]);
      }
      EXPECT_NEAR(r.performance_index[col], full.performance_index[col],
                  1e-10 * full.performance_index.cwiseAbs().maxCoeff() + 1e-300)
          << where << ": performance index, " << Describe(parameters[j]);
    }
    EXPECT_LT((r.fixed_point_jacobian - full.fixed_point_jacobian).norm(), 1e-10 * full.fixed_point_jacobian.norm())
        << where;
  }
}

TEST(ReducedSensitivity, ForwardAndAdjointRoutesMatchTheFullForwardRoute) {
  ExpectReducedRoutesMatchTheFullRoute(testing::SeedDesign(), "seed");
  ExpectReducedRoutesMatchTheFullRoute(testing::SeedDesign(0.0), "P_d = 0");
  Design passive = testing::SeedDesign();
  passive.control.law = ControlLaw::kPassive;
  ExpectReducedRoutesMatchTheFullRoute(passive, "passive");
  Design hysteretic = testing::SeedDesign(5.0);
  for (AxleParameters* a : {&hysteretic.vehicle.front, &hysteretic.vehicle.rear}) {
    a->bouc_wen.beta = 30;
    a->bouc_wen.gamma = 60;
    a->bouc_wen.n = 2.5;
    a->alpha = 0.05;
  }
  hysteretic.road.roughness = *Iso8608Roughness("E");
  ExpectReducedRoutesMatchTheFullRoute(hysteretic, "strong hysteresis, class E");
}

TEST(ReducedSensitivity, AutomaticRouteFollowsTheCounts) {
  EXPECT_EQ(CheaperRoute(1, 30), SensitivityRoute::kAdjoint);
  EXPECT_EQ(CheaperRoute(40, 2), SensitivityRoute::kForward);
  const Design d = testing::SeedDesign();
  const EquivalentLinearSolution sol = SolveEquivalentLinearization(d);
  const std::vector<CovarianceSeed> one(1);
  const ReducedSensitivity r = ComputeReducedSensitivity(d, sol, AllDesignParameters(), one);
  EXPECT_EQ(r.route, CheaperRoute(1, static_cast<int>(AllDesignParameters().size())));
  // A seed of the wrong shape is an argument error.
  std::vector<CovarianceSeed> bad(1);
  bad[0].covariance = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_THROW(ComputeReducedSensitivity(d, sol, AllDesignParameters(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace halfcar
