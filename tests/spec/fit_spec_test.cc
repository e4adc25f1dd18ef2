#include "spec/fit_spec.h"

#include <gtest/gtest.h>

#include "base/errors.h"

namespace halfcar {
namespace {

nlohmann::json Base() {
  return nlohmann::json::parse(R"({
    "loops": [{"file": "loop1.csv", "time": "t", "displacement": "x", "force": "F"},
              {"file": "/abs/loop2.csv"}],
    "fixed": {"A": 1.5, "initial_z": 0},
    "initial": {"stiffness": 20000, "alpha": 0.5, "beta": 10, "gamma": 10, "n": 1, "damping": 0},
    "bounds": {"n": [1, 4]},
    "loss": {"type": "huber", "scale": 20},
    "starts": 3})");
}

std::string ErrorOf(const nlohmann::json& spec) {
  try {
    ParseFitSpec(spec, "studies");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FitSpec, ParsesTheDocumentedExample) {
  const FitSpec s = ParseFitSpec(Base(), "studies");
  ASSERT_EQ(s.loops.size(), 2u);
  EXPECT_EQ(s.loops[0].path, "studies/loop1.csv");
  EXPECT_EQ(s.loops[1].path, "/abs/loop2.csv");
  EXPECT_EQ(s.loops[1].columns.force, "F");  // default column names
  EXPECT_EQ(*s.options.fixed[fit_parameter::kA], 1.5);
  EXPECT_EQ(*s.options.fixed_initial_z, 0.0);
  EXPECT_EQ(*s.options.initial[fit_parameter::kStiffness], 20000);
  EXPECT_EQ(s.options.lower[fit_parameter::kN], 1);
  EXPECT_EQ(s.options.upper[fit_parameter::kN], 4);
  EXPECT_EQ(s.options.loss, LossKind::kHuber);
  EXPECT_EQ(s.options.loss_scale, 20);
  EXPECT_EQ(s.options.starts, 3);
  const Gauge g = ChooseGauge(s.options);
  EXPECT_EQ(g.parameter, fit_parameter::kA);
  EXPECT_FALSE(g.by_default);
}

TEST(FitSpec, ErrorsNameJsonPathValueAndRule) {
  nlohmann::json s = Base();
  s["fixed"]["Beta"] = 3;
  EXPECT_NE(ErrorOf(s).find("/fixed/Beta: \"Beta\" is not allowed (expected a parameter name"), std::string::npos)
      << ErrorOf(s);
  s = Base();
  s["bounds"]["alpha"] = {0.2, 1.5};
  EXPECT_NE(ErrorOf(s).find("/bounds/alpha/1: 1.5 is not allowed"), std::string::npos) << ErrorOf(s);
  s = Base();
  s["bounds"]["n"] = {3, 2};
  EXPECT_NE(ErrorOf(s).find("/bounds/n: [3,2] is not allowed (expected lower < upper)"), std::string::npos);
  s = Base();
  s["bounds"]["A"] = {1, 2};
  EXPECT_NE(ErrorOf(s).find("/bounds/A:"), std::string::npos);  // A is fixed
  s = Base();
  s["initial"]["n"] = 5;
  EXPECT_NE(ErrorOf(s).find("/initial/n: 5 is not allowed (expected a finite number in [1, 4])"), std::string::npos)
      << ErrorOf(s);
  s = Base();
  s["loops"][0]["colour"] = "red";
  EXPECT_NE(ErrorOf(s).find("/loops/0/colour: unknown key"), std::string::npos);
  s = Base();
  s["loops"] = nlohmann::json::array();
  EXPECT_NE(ErrorOf(s).find("/loops: [] is not allowed"), std::string::npos);
  s = Base();
  s["loss"]["type"] = "l1";
  EXPECT_NE(ErrorOf(s).find("/loss/type: \"l1\" is not allowed"), std::string::npos);
  s = Base();
  s["fixed"]["stiffness"] = -1;
  s["initial"].erase("stiffness");  // a guess for a fixed parameter would be reported first
  EXPECT_NE(ErrorOf(s).find("/fixed/stiffness: -1 is not allowed (expected a finite number > 0)"), std::string::npos);
}

TEST(FitSpec, MissingLoopFileNamesItsJsonPath) {
  const FitSpec s = ParseFitSpec(Base(), "/nonexistent");
  try {
    ReadLoops(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/loops/0/file: \"loop1.csv\" is not allowed"), std::string::npos)
        << e.what();
  }
}

TEST(FitSpec, EverythingFixedIsRejected) {
  nlohmann::json s = Base();
  s.erase("initial");
  s.erase("bounds");
  s["fixed"] = {{"stiffness", 1e4}, {"alpha", 0.5}, {"damping", 0}, {"A", 1}, {"beta", 1},
                {"gamma", 1}, {"n", 1}, {"force_offset", 0}, {"initial_z", 0}};
  EXPECT_NE(ErrorOf(s).find("at least one parameter left to estimate"), std::string::npos);
}

}  // namespace
}  // namespace halfcar
