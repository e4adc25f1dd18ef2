#include "solver/design_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "model/iso8608_road_class.h"
#include "response/ride_metrics.h"
#include "support/richardson.h"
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


// Every differentiable output's exact derivative along every design field against Richardson
// differences of EvaluateDesign's values, the whole chain (fixed point, controller, spectral
// and ISO-weighted covariances, the output table's formulas) differentiated at once. Each
// derivative is compared as an elasticity e = (dy/dp) p / |y| on its own output's scale, to
// 1e-6 of itself plus the reference's own error:
// - its noise: the fixed point to 1e-12 over steps of 1e-3 p gives 1e-9 in D_h, 2e-9 in
//   D_h/2 and up to 3e-9 after Richardson's (4 D_h/2 - D_h)/3, so the floor is 5e-9; a
//   derivative below it cannot be told from zero by differences;
// - its truncation: for y ~ exp(a p) (a deep Gaussian tail, a lift-off probability of 1e-48
//   has e ~ 200) the extrapolation leaves (a h)^4 / 480 = (1e-3 e)^4 / 480 of itself.
// A wrong sign or factor fails wherever the elasticity exceeds the floor.
struct GradientCheck {
  double worst = 0, worst_small = 0;  // relative error (elasticities >= 1e-4); error below
  int checked = 0;

  void Add(const GradientCheck& o) {
    worst = std::max(worst, o.worst);
    worst_small = std::max(worst_small, o.worst_small);
    checked += o.checked;
  }
  void Record() const {
    char text[64];
    std::snprintf(text, sizeof text, "%.2e", worst);
    ::testing::Test::RecordProperty("worst_relative_error", text);
    std::snprintf(text, sizeof text, "%.2e", worst_small);
    ::testing::Test::RecordProperty("worst_error_of_small_elasticities", text);
    ::testing::Test::RecordProperty("derivatives_checked", checked);
  }
};

GradientCheck CheckOutputGradients(const Design& d, const std::string& label) {
  LinearizationOptions tight;
  tight.tolerance = 1e-12;
  tight.max_iterations = 1000;
  const std::vector<DesignParameter> parameters = AllDesignParameters();
  const DesignEvaluation e = EvaluateDesign(d, tight, parameters);
  const std::vector<int>& rows = e.layout->differentiable();
  const auto values = [&](const Design& at) {
    const DesignEvaluation v = EvaluateDesign(at, tight);
    EXPECT_EQ(v.layout->id(), e.layout->id());
    Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r) y[static_cast<Eigen::Index>(r)] = v.value(rows[r]);
    return y;
  };
  const Eigen::VectorXd y = values(d);
  double worst = 0, worst_small = 0;
  int checked = 0;
  for (size_t j = 0; j < parameters.size(); ++j) {
    const DesignParameter p = parameters[j];
    const double x = ValueOf(d, p);
    const Eigen::VectorXd fd = testing::RichardsonDerivative(d, p, testing::ScaleAtZero(d, p), values);
    for (size_t r = 0; r < rows.size(); ++r) {
      const Eigen::Index i = static_cast<Eigen::Index>(r);
      const double exact = e.gradient(i, static_cast<Eigen::Index>(j));
      const double scale = (x != 0 ? std::abs(x) : testing::ScaleAtZero(d, p)) / (y[i] != 0 ? std::abs(y[i]) : 1.0);
      const double error = std::abs(exact - fd[i]) * scale;
      const double elasticity = std::abs(fd[i]) * scale;
      if (elasticity >= 1e-4) {
        worst = std::max(worst, error / elasticity);
      } else {
        worst_small = std::max(worst_small, error);
      }
      ++checked;
      const double truncation = std::pow(1e-3 * elasticity, 4) / 480;
      EXPECT_LE(error, (1e-6 + 2 * truncation) * elasticity + 5e-9)
          << label << ": d" << e.layout->entries()[static_cast<size_t>(rows[r])].pointer << "/d("
          << Describe(p) << ") exact " << exact << " finite differences " << fd[i];
    }
  }
  return {worst, worst_small, checked};
}

void ExpectOutputGradientsMatch(const Design& d, const std::string& label) {
  CheckOutputGradients(d, label).Record();
}

Design WithPointsRattleSpacesAndHealth(Design d, const std::string& road_class, double speed) {
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  d.vehicle.front.rattle_space = 0.03;
  d.vehicle.rear.rattle_space = 0.022;
  d.health.exposure_hours = 2.5;
  d.road.roughness = *Iso8608Roughness(road_class);
  d.road.speed = speed;
  return d;
}

TEST(EvaluateDesignGradient, EveryOutputOnClassCWithPreview) {
  ExpectOutputGradientsMatch(WithPointsRattleSpacesAndHealth(testing::SeedDesign(2.0), "C", 25),
                             "points, class C, P_d = 2 m");
}

TEST(EvaluateDesignGradient, EveryOutputOnClassEWithoutPreviewWhereTheTyresLiftOff) {
  const Design d = WithPointsRattleSpacesAndHealth(testing::SeedDesign(0.0), "E", 30);
  const DesignEvaluation e = EvaluateDesign(d, {});
  // The probabilities are large enough here for their derivatives to be checked on their
  // own scale, not only as round-off.
  EXPECT_GT(e.value(*e.layout->Find("/road_holding/front/lift_off_probability")), 1e-6);
  EXPECT_GT(e.value(*e.layout->Find("/working_space/rear/exceedance_probability")), 1e-3);
  ExpectOutputGradientsMatch(d, "points, class E, P_d = 0");
}

TEST(EvaluateDesignGradient, EveryOutputOfThePassiveCarOnClassE) {
  Design d = WithPointsRattleSpacesAndHealth(testing::SeedDesign(), "E", 20);
  d.control.law = ControlLaw::kPassive;
  ExpectOutputGradientsMatch(d, "passive, class E");
}

TEST(EvaluateDesignGradient, EveryOutputOfTheAccelerationWeightedController) {
  Design d = WithPointsRattleSpacesAndHealth(testing::SeedDesign(), "D", 30);
  d.control.body = {3e-2, 1e-2};
  ExpectOutputGradientsMatch(d, "heave and pitch weighted, class D");
}

// The 8 designs of the sensitivity's own tests (sensitivity_test), each given two seats,
// rattle spaces and an exposure on its own road: every ride measure along every field.
TEST(EvaluateDesignGradient, EveryOutputOnTheSensitivitysEightDesigns) {
  const auto seated = [](Design d) {
    d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
    d.vehicle.front.rattle_space = 0.03;
    d.vehicle.rear.rattle_space = 0.022;
    d.health.exposure_hours = 2.5;
    return d;
  };
  const auto hysteretic = [](Design d, double n, double beta, double gamma, double alpha) {
    for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
      a->bouc_wen.n = n;
      if (beta > 0) a->bouc_wen.beta = beta;
      if (gamma > 0) a->bouc_wen.gamma = gamma;
      if (alpha > 0) a->alpha = alpha;
    }
    return d;
  };
  Design passive = testing::SeedDesign();
  passive.control.law = ControlLaw::kPassive;
  Design plain = testing::SeedDesign(0.0);
  plain.control.wheelbase_preview = false;
  Design slow = testing::SeedDesign(10.0);
  slow.road.speed = 5;
  Design high_gain = testing::SeedDesign();
  high_gain.control.front.control_force = high_gain.control.rear.control_force = 1e-10;
  const std::pair<std::string, Design> designs[] = {
      {"seed", testing::SeedDesign()},
      {"passive", passive},
      {"plain LQR", plain},
      {"P_d = 0", testing::SeedDesign(0.0)},
      {"n = 1.5", hysteretic(testing::SeedDesign(), 1.5, 0, 0, 0)},
      {"strong hysteresis", hysteretic(testing::SeedDesign(), 1.0, 30, 60, 0.05)},
      {"V = 5 m/s, P_d = 10 m", slow},
      {"high gain", high_gain}};
  GradientCheck all;
  for (const auto& [label, d] : designs) all.Add(CheckOutputGradients(seated(d), label));
  all.Record();
}

// The derivatives of a few outputs (`gradient_outputs`) come by another route than every
// output's: the outputs' seeds on P and W from Dual passes of the statistics, then the
// reduced sensitivity, by the adjoint for a study's few outputs along every field and by the
// forward mode for many. Both must give the forward pass's numbers, to round-off on each
// derivative's own scale (its row's largest along the fields), and NaN in the other rows.
void ExpectOutputSubsetGradientsMatch(const Design& d, const std::vector<std::string>& outputs) {
  const std::vector<DesignParameter> parameters = AllDesignParameters();
  const DesignEvaluation full = EvaluateDesign(d, {}, parameters);
  const DesignEvaluation part = EvaluateDesign(d, {}, parameters, outputs);
  ASSERT_EQ(part.gradient.rows(), full.gradient.rows());
  ASSERT_EQ(part.gradient.cols(), full.gradient.cols());
  const std::vector<int>& rows = full.layout->differentiable();
  int compared = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Index i = static_cast<Eigen::Index>(r);
    const std::string& pointer = full.layout->entries()[static_cast<size_t>(rows[r])].pointer;
    const bool wanted = std::find(outputs.begin(), outputs.end(), pointer) != outputs.end();
    if (!wanted) {
      EXPECT_TRUE(part.gradient.row(i).array().isNaN().all()) << pointer;
      continue;
    }
    ++compared;
    const double scale = full.gradient.row(i).cwiseAbs().maxCoeff();
    for (Eigen::Index j = 0; j < full.gradient.cols(); ++j) {
      EXPECT_NEAR(part.gradient(i, j), full.gradient(i, j), 1e-9 * scale + 1e-300)
          << pointer << " along " << Describe(parameters[static_cast<size_t>(j)]);
    }
  }
  EXPECT_GT(compared, 0);
}

// A study's outputs: comfort at a seat, road holding, working space, an rms, the index.
const std::vector<std::string> kStudyOutputs = {
    "/comfort/driver/total_value", "/road_holding/front/dynamic_load_coefficient",
    "/working_space/rear/exceedance_probability", "/rms/front/tyre_deflection",
    "/performance_index", "/not/an/output"};

std::vector<std::string> EveryDifferentiableOutput(const Design& d) {
  const DesignEvaluation e = EvaluateDesign(d, {});
  std::vector<std::string> all;
  for (int r : e.layout->differentiable()) all.push_back(e.layout->entries()[static_cast<size_t>(r)].pointer);
  return all;
}

TEST(EvaluateDesignGradient, AStudysOutputsByTheReducedRouteAreTheForwardPasss) {
  const Design designs[] = {WithPointsRattleSpacesAndHealth(testing::SeedDesign(2.0), "C", 25),
                            WithPointsRattleSpacesAndHealth(testing::SeedDesign(0.0), "E", 30),
                            [] {
                              Design d = WithPointsRattleSpacesAndHealth(testing::SeedDesign(), "E", 20);
                              d.control.law = ControlLaw::kPassive;
                              return d;
                            }(),
                            [] {
                              Design d = WithPointsRattleSpacesAndHealth(testing::SeedDesign(), "D", 30);
                              d.control.body = {3e-2, 1e-2};
                              return d;
                            }()};
  // The adjoint for a study's few outputs along the 33 fields, the forward mode for all.
  ASSERT_EQ(CheaperRoute(5, static_cast<int>(AllDesignParameters().size())), SensitivityRoute::kAdjoint);
  for (const Design& d : designs) {
    ExpectOutputSubsetGradientsMatch(d, kStudyOutputs);
    ExpectOutputSubsetGradientsMatch(d, {"/comfort/rear_passenger/total_value"});
    const std::vector<std::string> all = EveryDifferentiableOutput(d);
    ASSERT_EQ(CheaperRoute(static_cast<int>(all.size()), static_cast<int>(AllDesignParameters().size())),
              SensitivityRoute::kForward);
    ExpectOutputSubsetGradientsMatch(d, all);
  }
}

// Every numeric output has a derivative but the fixed point's own counts, labels and
// matrices (and the rows the solution gives without one).
TEST(EvaluateDesignGradient, EveryResponseNumberIsDifferentiable) {
  const Design d = WithPointsRattleSpacesAndHealth(testing::SeedDesign(), "C", 25);
  const DesignEvaluation e = EvaluateDesign(d, {});
  for (const OutputLayout::Entry& entry : e.layout->entries()) {
    const OutputDeclaration& decl = entry.declaration();
    if (decl.group != OutputGroup::kResponse || decl.kind != OutputKind::kNumber) continue;
    EXPECT_TRUE(decl.differentiable) << entry.pointer;
  }
}

}  // namespace
}  // namespace halfcar
