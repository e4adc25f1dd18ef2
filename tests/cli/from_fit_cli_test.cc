// End to end: `halfcar fit` on the shipped example loops, then `evaluate` and `simulate` of
// the seed vehicle with both springs taken from that fit result ("from_fit").
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "report/evaluation_report.h"
#include "simulation/rms_statistics.h"
#include "solver/statistical_linearization.h"
#include "spec/json_reader.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunHalfcar;

class FromFitCli : public ::testing::Test {
 protected:
  // One fit for the whole suite (it is the slow part); each test writes its own spec.
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("halfcar_from_fit_cli_" + testing::UniqueTag());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "fit");
    fit_ = RunHalfcar("fit " + testing::StudiesDir() + "/fit_example.json --no-plots -o " +
                      FitFile().string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    ASSERT_EQ(fit_.exit_code, 0) << fit_.err;
    ASSERT_TRUE(fs::is_regular_file(FitFile()));
  }

  static fs::path FitFile() { return dir_ / "fit" / "fit.json"; }

  // The seed spec with both axles' springs replaced by the fit, referenced relative to the
  // spec file as a user would.
  static json FromFitSpec() {
    json spec = testing::SeedSpec();
    for (const char* axle : {"front", "rear"}) {
      json& a = spec["vehicle"][axle];
      for (const char* key : {"stiffness", "alpha", "damping", "bouc_wen"}) a.erase(key);
      a["from_fit"] = "fit/fit.json";
    }
    return spec;
  }

  static std::string WriteSpec(const std::string& name, const json& spec) {
    const fs::path file = dir_ / name;
    std::ofstream(file) << spec.dump(1);
    return file.string();
  }

  // The seed design with the spring fields set from the fit result's numbers, built here
  // without the spec layer's from_fit.
  static Design FittedDesign() {
    const json fit = json::parse(std::ifstream(FitFile()));
    Design d = testing::SeedDesign();
    for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
      a->stiffness = fit["suspension"]["stiffness"].get<double>();
      a->alpha = fit["suspension"]["alpha"].get<double>();
      a->damping = fit["suspension"]["damping"].get<double>();
      a->bouc_wen.A = fit["bouc_wen"]["A"].get<double>();
      a->bouc_wen.beta = fit["bouc_wen"]["beta"].get<double>();
      a->bouc_wen.gamma = fit["bouc_wen"]["gamma"].get<double>();
      a->bouc_wen.n = fit["bouc_wen"]["n"].get<double>();
    }
    return d;
  }

  static inline fs::path dir_;
  static inline testing::CliResult fit_;
};

// Every leaf of two rms trees, exactly: the same design through the same code must give the
// same doubles (JSON numbers round-trip).
void ExpectSameRms(const json& actual, const json& expected) {
  for (const char* group : {"front", "rear", "body"}) {
    ASSERT_TRUE(actual.contains(group)) << actual.dump();
    for (auto it = expected[group].begin(); it != expected[group].end(); ++it) {
      EXPECT_EQ(actual[group][it.key()].get<double>(), it.value().get<double>())
          << group << "/" << it.key();
    }
  }
}

// The rms tree the library gives for `design`.
json RmsOf(const Design& design) {
  return EvaluationToJson(EvaluateDesign(design, {}), nullptr)["rms"];
}

// The spring scripts/make_fit_data.sh made the example loops with (1 % force noise).
const std::pair<const char*, double> kExampleSpring[] = {
    {"stiffness", 20000}, {"alpha", 0.6}, {"damping", 800}, {"A", 1},
    {"beta", 700}, {"gamma", 2100}, {"n", 1.5}, {"force_offset", 15}};

TEST_F(FromFitCli, FitRecoversTheSpringTheExampleLoopsWereMadeWith) {
  // A is the gauge (held at 1); every other parameter within 4 of its reported standard
  // errors of the spring the data were made with (7 comparisons, each failing by chance with
  // probability 6e-5 for a Gaussian estimate; FitCommand.StandardErrorsAreWhatTheNoiseGives
  // bounds the standard errors themselves).
  const json fit = json::parse(std::ifstream(FitFile()));
  for (const auto& [name, truth] : kExampleSpring) {
    SCOPED_TRACE(name);
    if (fit["std_errors"][name].is_null()) {
      EXPECT_EQ(fit["parameters"][name].get<double>(), truth);  // fixed
      continue;
    }
    const double estimate = fit["parameters"][name], se = fit["std_errors"][name];
    EXPECT_GT(se, 0.0);
    EXPECT_LE(std::abs(estimate - truth), 4 * se) << estimate << " +- " << se;
  }
  EXPECT_EQ(fit["bouc_wen"]["A"].get<double>(), 1.0);
}

TEST_F(FromFitCli, EvaluateLinearizesTheFittedSprings) {
  const json spec = FromFitSpec();
  const std::string out = (dir_ / "evaluate.json").string();
  const auto r = RunHalfcar("evaluate " + WriteSpec("spec.json", spec) + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = ReadJsonFile(out);
  EXPECT_EQ(doc["spec"], spec);  // the spec as written: from_fit, not the resolved numbers

  const EquivalentLinearSolution direct = SolveEquivalentLinearization(FittedDesign());
  ExpectSameRms(doc["rms"], RmsOf(FittedDesign()));
  EXPECT_EQ(doc["linearization"]["front"]["C_eq"].get<double>(), direct.front.C);
  EXPECT_EQ(doc["linearization"]["front"]["K_eq"].get<double>(), direct.front.K);
  EXPECT_EQ(doc["linearization"]["rear"]["C_eq"].get<double>(), direct.rear.C);
  EXPECT_EQ(doc["linearization"]["rear"]["K_eq"].get<double>(), direct.rear.K);
  EXPECT_EQ(doc["performance_index"].get<double>(), direct.response.performance_index);

  // The comparison can tell springs apart: the seed's own Bouc-Wen law (A 1.5, beta = gamma
  // = 0.5, n 1: hardly saturating at these strokes) gives another hysteretic response.
  const EquivalentLinearSolution seed = SolveEquivalentLinearization(testing::SeedDesign());
  const double fitted_z = doc["rms"]["front"]["hysteretic_displacement"].get<double>();
  EXPECT_GT(std::abs(fitted_z - seed.response.front.hysteretic_displacement), 0.05 * fitted_z);
}

TEST_F(FromFitCli, DampingNextToFromFitOverridesTheFittedOne) {
  json spec = FromFitSpec();
  spec["vehicle"]["front"]["damping"] = 1500;
  const auto r = RunHalfcar("evaluate " + WriteSpec("override.json", spec));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["spec"], spec);

  Design design = FittedDesign();
  ASSERT_NE(design.vehicle.front.damping, 1500.0);  // else the override would prove nothing
  design.vehicle.front.damping = 1500;
  ExpectSameRms(doc["rms"], RmsOf(design));
  // Only the front damper changed: the rear still has the fitted one, and the response moved.
  const EquivalentLinearSolution fitted = SolveEquivalentLinearization(FittedDesign());
  EXPECT_NE(doc["rms"]["front"]["suspension_stroke"].get<double>(),
            fitted.response.front.suspension_stroke);
}

// The simulate document's keys, one place each.
constexpr const char* kRms = "rms";
constexpr const char* kRmsStderr = "rms_stderr";
constexpr const char* kBandLimited = "band_limited_linear";

TEST_F(FromFitCli, SimulateReportsRmsWithStandardErrorsForTheFittedDesign) {
  json spec = FromFitSpec();
  const int realizations = 8;
  spec["monte_carlo"] = {{"realizations", realizations}, {"duration", 42}, {"transient", 2},
                         {"seed", 5}, {"threads", 2}};
  const std::string out = (dir_ / "simulate.json").string();
  const auto r = RunHalfcar("simulate " + WriteSpec("simulate.json", spec) + " -o " + out +
                            " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = ReadJsonFile(out);
  EXPECT_EQ(doc["spec"], spec);
  EXPECT_EQ(doc["realizations"], realizations);

  // The equivalent-linear reference is the fitted design's, exactly what evaluate gives.
  const Design fitted = FittedDesign();
  const EquivalentLinearSolution direct = SolveEquivalentLinearization(fitted);
  ExpectSameRms(doc["equivalent_linear"]["rms"], RmsOf(fitted));

  const json linear = RmsOf(FittedDesign());
  for (const char* group : {"front", "rear", "body"}) {
    for (auto it = linear[group].begin(); it != linear[group].end(); ++it) {
      SCOPED_TRACE(std::string(group) + "/" + it.key());
      const double rms = doc[kRms][group][it.key()].get<double>();
      const double stderr_ = doc[kRmsStderr][group][it.key()].get<double>();
      const json& ci = doc["rms_ci95"][group][it.key()];
      EXPECT_GT(rms, 0.0);
      // Different road realizations: a positive, finite sampling error.
      EXPECT_GT(stderr_, 0.0);
      EXPECT_TRUE(std::isfinite(stderr_));
      ASSERT_EQ(ci.size(), 2u);
      EXPECT_LE(ci[0].get<double>(), rms);
      EXPECT_GE(ci[1].get<double>(), rms);
    }
  }
  // The nonlinear simulation of the fitted springs against their band-limited equivalent-linear
  // model (the same road cut-off, so the white-noise theory's extra road content is not a
  // difference). Two sources of difference remain:
  // - sampling: the pooled rms lies within t standard errors of its expectation, t the
  //   Student quantile with R - 1 degrees of freedom at level 1 - 1e-3 for the 8 comparisons
  //   together (Bonferroni);
  // - the Gaussian closure, which describes the hysteretic displacement z only on average:
  //   the mechanical outputs, on which z acts only through (1 - alpha) k z, agree to within
  //   1 % of their value even with strong hysteresis (docs/method.md §7; 0.4 % at most on
  //   this spring), which the bound adds.
  const double t = StudentTQuantile(1 - 1e-3 / (2 * 8), realizations - 1);
  const double closure = 0.01;
  const json& band = doc[kBandLimited][kRms];
  auto expect_close = [&](const char* group, const char* q) {
    const double mc = doc[kRms][group][q], se = doc[kRmsStderr][group][q], ref = band[group][q];
    EXPECT_NEAR(mc, ref, t * se + closure * ref)
        << group << "/" << q << ": simulated " << mc << " +- " << se << ", linear " << ref;
  };
  for (const char* axle : {"front", "rear"}) {
    for (const char* q : {"suspension_stroke", "tyre_deflection", "control_force"}) {
      expect_close(axle, q);
    }
  }
  expect_close("body", "heave_acceleration");
  expect_close("body", "pitch_acceleration");
  // z itself: the closure underestimates the rms of a saturating z (by 17-19 % on this spring,
  // as in MonteCarlo.StrongHysteresisSeparatesZFromTheEquivalentLinearValue), and no z
  // exceeds the Bouc–Wen law's ultimate value z_u = (A / (beta + gamma))^(1/n). A simulation
  // of another spring (the seed's, whose z rms is about four times the fitted one's) or of a
  // linear z would fall outside.
  const BoucWenParameters& law = fitted.vehicle.front.bouc_wen;
  const double z_ultimate = std::pow(law.A / (law.beta + law.gamma), 1 / law.n);
  for (const char* axle : {"front", "rear"}) {
    const double mc = doc[kRms][axle]["hysteretic_displacement"];
    const double se = doc[kRmsStderr][axle]["hysteretic_displacement"];
    const double ref = band[axle]["hysteretic_displacement"];
    EXPECT_GT(mc - ref, t * se) << axle << ": simulated " << mc << " +- " << se << ", linear " << ref;
    EXPECT_LT(mc, z_ultimate) << axle;
  }
}

}  // namespace
}  // namespace halfcar
