// A design spec taking its spring from a fit result ("from_fit").
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "fitting/synthetic_loops.h"
#include "spec/design_spec.h"
#include "support/fit_loops.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

nlohmann::json Axle(double cg) {
  return {{"cg_distance", cg}, {"unsprung_mass", 40}, {"tyre_stiffness", 175500},
          {"damping", 1000}, {"stiffness", 20000}, {"alpha", 0.8},
          {"bouc_wen", {{"A", 1}, {"beta", 0.5}, {"gamma", 0.5}, {"n", 1}}}};
}

nlohmann::json Spec() {
  return {{"vehicle", {{"sprung_mass", 730}, {"pitch_inertia", 1230}, {"front", Axle(1.0)}, {"rear", Axle(1.5)}}},
          {"road", {{"roughness", 1e-5}, {"speed", 20}}},
          {"control", {{"law", "passive"}}}};
}

// A hand-written fit result: only the blocks from_fit reads matter.
fs::path WriteFit(const fs::path& dir) {
  fs::create_directories(dir / "results");
  nlohmann::json fit = {{"suspension", {{"stiffness", 21500.0}, {"alpha", 0.62}, {"damping", 730.0}}},
                        {"bouc_wen", {{"A", 1.0}, {"beta", 640.0}, {"gamma", 1900.0}, {"n", 1.5}}},
                        {"parameters", {}}, {"version", "test"}};
  std::ofstream(dir / "results" / "fit.json") << fit.dump();
  return dir / "results" / "fit.json";
}

nlohmann::json FromFitAxle(double cg) {
  nlohmann::json a = Axle(cg);
  for (const char* key : {"damping", "stiffness", "alpha", "bouc_wen"}) a.erase(key);
  a["from_fit"] = "results/fit.json";
  return a;
}

TEST(FromFit, SpringComesFromTheFitResult) {
  const fs::path dir = testing::FreshDir("from_fit_ok");
  WriteFit(dir);
  nlohmann::json spec = Spec();
  spec["vehicle"]["front"] = FromFitAxle(1.0);
  const Design d = ParseDesignSpec(spec, dir.string()).design;
  EXPECT_EQ(d.vehicle.front.stiffness, 21500.0);
  EXPECT_EQ(d.vehicle.front.alpha, 0.62);
  EXPECT_EQ(d.vehicle.front.damping, 730.0);
  EXPECT_EQ(d.vehicle.front.bouc_wen.beta, 640.0);
  EXPECT_EQ(d.vehicle.front.bouc_wen.gamma, 1900.0);
  EXPECT_EQ(d.vehicle.front.bouc_wen.n, 1.5);
  EXPECT_EQ(d.vehicle.front.cg_distance, 1.0);
  EXPECT_EQ(d.vehicle.rear.stiffness, 20000.0);  // untouched axle
}

TEST(FromFit, ExplicitKeysOverrideTheFit) {
  const fs::path dir = testing::FreshDir("from_fit_override");
  WriteFit(dir);
  nlohmann::json spec = Spec();
  spec["vehicle"]["front"] = FromFitAxle(1.0);
  spec["vehicle"]["front"]["damping"] = 1500;
  spec["vehicle"]["front"]["bouc_wen"] = {{"A", 1.5}, {"beta", 1}, {"gamma", 2}, {"n", 2}};
  const Design d = ParseDesignSpec(spec, dir.string()).design;
  EXPECT_EQ(d.vehicle.front.damping, 1500.0);
  EXPECT_EQ(d.vehicle.front.bouc_wen.A, 1.5);
  EXPECT_EQ(d.vehicle.front.stiffness, 21500.0);  // not overridden
}

TEST(FromFit, MissingOrMalformedFitIsInputError) {
  const fs::path dir = testing::FreshDir("from_fit_bad");
  nlohmann::json spec = Spec();
  spec["vehicle"]["rear"] = FromFitAxle(1.5);
  try {
    ParseDesignSpec(spec, dir.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/vehicle/rear/from_fit: \"results/fit.json\" is not allowed"),
              std::string::npos) << e.what();
  }
  fs::create_directories(dir / "results");
  std::ofstream(dir / "results" / "fit.json") << R"({"suspension": {"stiffness": 1, "alpha": 2, "damping": 0}})";
  try {
    ParseDesignSpec(spec, dir.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fit.json#/suspension/alpha: 2 is not allowed"), std::string::npos)
        << e.what();
  }
}

// The whole chain: halfcar fit, then a spec using its result.
TEST(FromFit, RealFitResultFeedsADesign) {
  const fs::path dir = testing::FreshDir("from_fit_chain");
  SharedVector p{};
  p[fit_parameter::kStiffness] = 22000; p[fit_parameter::kAlpha] = 0.6; p[fit_parameter::kDamping] = 400;
  p[fit_parameter::kA] = 1; p[fit_parameter::kBeta] = 60; p[fit_parameter::kGamma] = 140; p[fit_parameter::kN] = 1;
  SyntheticLoopSpec s;
  s.samples = 600; s.amplitude = 0.012; s.force_noise = 0.005;
  testing::WriteCsv(SimulateLoop(p, s), dir / "loop.csv");
  std::ofstream(dir / "FIT.json") << R"({"loops": [{"file": "loop.csv", "time": "time", "displacement": "stroke", "force": "load"}]})";
  fs::create_directories(dir / "results");
  const auto r = testing::Run("fit " + (dir / "FIT.json").string() + " --no-plots -o " +
                                       (dir / "results" / "fit.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json spec = Spec();
  spec["vehicle"]["front"] = FromFitAxle(1.0);
  const Design d = ParseDesignSpec(spec, dir.string()).design;
  const nlohmann::json fit = nlohmann::json::parse(std::ifstream(dir / "results" / "fit.json"));
  EXPECT_EQ(d.vehicle.front.stiffness, fit["parameters"]["stiffness"].get<double>());
  EXPECT_EQ(d.vehicle.front.bouc_wen.gamma, fit["parameters"]["gamma"].get<double>());
  EXPECT_NEAR(d.vehicle.front.stiffness, 22000, 0.02 * 22000);
}

}  // namespace
}  // namespace halfcar
