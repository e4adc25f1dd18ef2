// End-to-end: halfcar fit on CSV files written from the simulator.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fitting/synthetic_loops.h"
#include "support/fit_loops.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

SharedVector Truth() {
  SharedVector p{};
  p[fit_parameter::kStiffness] = 25000; p[fit_parameter::kAlpha] = 0.5; p[fit_parameter::kDamping] = 500; p[fit_parameter::kA] = 1;
  p[fit_parameter::kBeta] = 100; p[fit_parameter::kGamma] = 150; p[fit_parameter::kN] = 1; p[fit_parameter::kForceOffset] = -8;
  return p;
}

fs::path MakeFitDir(const std::string& name) {
  const fs::path dir = testing::FreshDir(name);
  fs::create_directories(dir / "data");
  const double amplitudes[2] = {0.006, 0.015};
  for (int l = 0; l < 2; ++l) {
    SyntheticLoopSpec spec;
    spec.amplitude = amplitudes[l]; spec.samples = 800; spec.force_noise = 0.01; spec.seed = 40 + l;
    testing::WriteCsv(SimulateLoop(Truth(), spec), dir / "data" / ("loop" + std::to_string(l) + ".csv"));
  }
  std::ofstream(dir / "FIT.json") << R"({"loops": [
      {"file": "data/loop0.csv", "time": "time", "displacement": "stroke", "force": "load"},
      {"file": "data/loop1.csv", "time": "time", "displacement": "stroke", "force": "load"}],
    "fixed": {"A": 1.0}, "bounds": {"n": [1, 4]}})";
  return dir;
}

TEST(FitCommand, WritesResultWithAllBlocksAndPlots) {
  const fs::path dir = MakeFitDir("fit_cli_ok");
  const auto r = testing::Run("fit " + (dir / "FIT.json").string() + " -o " + (dir / "out" / "fit.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "out" / "fit.json"));
  for (const char* key : {"parameters", "std_errors", "correlation", "fixed", "loops", "overall",
                          "solver", "bouc_wen", "suspension", "spec", "version", "gauge"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["fixed"]["A"], 1.0);
  EXPECT_TRUE(j["std_errors"]["A"].is_null());
  EXPECT_EQ(j["loops"].size(), 2u);
  EXPECT_EQ(j["spec"]["bounds"]["n"][1], 4);
  EXPECT_EQ(j["solver"]["termination"], "CONVERGENCE");
  EXPECT_NE(j["solver"]["brief_report"].get<std::string>().find("Ceres Solver Report"), std::string::npos);
  const SharedVector truth = Truth();
  for (int p : {fit_parameter::kStiffness, fit_parameter::kAlpha, fit_parameter::kGamma}) {
    const double est = j["parameters"][ParamName(p)], se = j["std_errors"][ParamName(p)];
    EXPECT_LE(std::abs(est - truth[p]), 4 * se) << ParamName(p);
  }
  EXPECT_EQ(j["suspension"]["stiffness"], j["parameters"]["stiffness"]);
  EXPECT_EQ(j["bouc_wen"]["gamma"], j["parameters"]["gamma"]);
  EXPECT_EQ(j["correlation"]["matrix"].size(), j["correlation"]["parameters"].size());
  // Units of the physical numbers, each naming a number (or null) of the document, in the
  // units docs/spec.md gives the design fields.
  const nlohmann::json& units = j["units"];
  for (const auto& [pointer, unit] : units.items()) {
    const nlohmann::json::json_pointer at(pointer);
    ASSERT_TRUE(j.contains(at)) << pointer;
    EXPECT_TRUE(j.at(at).is_number() || j.at(at).is_null()) << pointer;
  }
  EXPECT_EQ(units["/suspension/stiffness"], "N/m");
  EXPECT_EQ(units["/suspension/damping"], "N s/m");
  EXPECT_EQ(units["/parameters/beta"], "m^-n");
  EXPECT_EQ(units["/std_errors/force_offset"], "N");
  EXPECT_EQ(units["/fixed/A"], "-");
  EXPECT_EQ(units["/loops/1/rmse"], "N");
  EXPECT_EQ(units["/loops/0/initial_z"], "m");
  EXPECT_EQ(units["/overall/r2"], "-");
  EXPECT_EQ(units["/gauge/value"], "-");  // A, held at 1
  EXPECT_FALSE(units.contains("/solver/iterations"));  // a count
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    for (int l = 0; l < 2; ++l) {
      const std::string svg = "fit_loop" + std::to_string(l + 1) + ".svg";
      EXPECT_EQ(j["loops"][l]["plot"], svg);  // SVG by default, relative to the result file
      EXPECT_TRUE(fs::exists(dir / "out" / svg)) << svg;
    }
  }
}

// --plot-format png draws PNG figures (the same loops, named .png); a format that is neither
// is bad usage: exit 2, one line naming the option, the value and what is allowed, no result.
TEST(FitCommand, PlotFormatPngOrSvgOnly) {
  const fs::path dir = MakeFitDir("fit_cli_format");
  const std::string spec = (dir / "FIT.json").string();
  const auto bad = testing::Run("fit " + spec + " --plot-format gif -o " + (dir / "bad.json").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(bad.output, "halfcar: error: --plot-format: gif not in {svg,png}\n");
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const auto r = testing::Run("fit " + spec + " --plot-format png -o " + (dir / "png" / "fit.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "png" / "fit.json"));
  for (int l = 0; l < 2; ++l) {
    const std::string png = "fit_loop" + std::to_string(l + 1) + ".png";
    EXPECT_EQ(j["loops"][l]["plot"], png);
    std::ifstream in(dir / "png" / png, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    EXPECT_FALSE(fs::exists(dir / "png" / (png + ".partial.png")));
  }
  // SVG into the same directory replaces the PNG figures of the earlier run.
  const auto svg = testing::Run("fit " + spec + " -o " + (dir / "png" / "fit.json").string());
  ASSERT_EQ(svg.exit_code, 0) << svg.output;
  for (int l = 1; l <= 2; ++l) {
    EXPECT_TRUE(fs::exists(dir / "png" / ("fit_loop" + std::to_string(l) + ".svg")));
    EXPECT_FALSE(fs::exists(dir / "png" / ("fit_loop" + std::to_string(l) + ".png")));
  }
}

// Each bad CSV: exit 2, one line naming file:line:column, and no result file.
TEST(FitCommand, BadCsvIsExitTwoWithLocationAndNoOutput) {
  const fs::path dir = MakeFitDir("fit_cli_bad");
  struct Bad { int line; std::string text; std::string where; };
  const Bad cases[] = {{5, "0.004,abc,1", "loop0.csv:5:2:"},
                       {6, "0.004,0.001,nan", "loop0.csv:6:3:"},
                       {7, "0,0.001,1", "loop0.csv:7:1:"},  // time goes back
                       {1, "time,x,load", "loop0.csv:1:"}};  // missing column
  for (const Bad& b : cases) {
    fs::path csv = dir / "data" / "loop0.csv";
    std::ifstream in(dir / "data" / "loop1.csv");
    std::string text, line;
    for (int i = 1; std::getline(in, line); ++i) text += (i == b.line ? b.text : line) + "\n";
    std::ofstream(csv) << text;
    const fs::path out = dir / "bad.json";
    const auto r = testing::Run("fit " + (dir / "FIT.json").string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(b.where), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir / "bad_loop1.svg"));
  }
  // Too short to be a loop.
  std::ofstream(dir / "data" / "loop0.csv") << "time,stroke,load\n0,0,0\n1,1,1\n2,0,0\n";
  const auto r = testing::Run("fit " + (dir / "FIT.json").string() + " -o " + (dir / "bad.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("loop0.csv:4:2: 3 samples"), std::string::npos) << r.output;
}

// The Ceres solve is a plugin (halfcar_ceres_fit.so). Without it a fit is an installation
// error, exit 4, one line naming where it looked, and no result file; with it (found through
// the build tree) the same fit runs.
TEST(FitCommand, WithoutItsPluginIsAnInstallationErrorAndNoOutput) {
  const fs::path dir = MakeFitDir("fit_cli_plugin");
  const fs::path empty = dir / "no_plugins";
  fs::create_directories(empty);
  const std::string args =
      "fit " + (dir / "FIT.json").string() + " --no-plots -o " + (dir / "out" / "fit.json").string();
  ::setenv("HALFCAR_PLUGIN_DIR", empty.c_str(), 1);
  const auto missing = testing::Run(args);
  ::unsetenv("HALFCAR_PLUGIN_DIR");
  EXPECT_EQ(missing.exit_code, 4) << missing.output;
  EXPECT_EQ(missing.output,
            "halfcar fit: installation error: the fit plugin halfcar_ceres_fit.so is not "
            "installed (looked for " + (empty / "halfcar_ceres_fit.so").string() +
                "); reinstall halfcar or set HALFCAR_PLUGIN_DIR to its directory\n");
  EXPECT_FALSE(fs::exists(dir / "out" / "fit.json"));
  const auto found = testing::Run(args);
  EXPECT_EQ(found.exit_code, 0) << found.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "fit.json"));
}

TEST(FitCommand, BadSpecIsExitTwoWithJsonPath) {
  const fs::path dir = MakeFitDir("fit_cli_spec");
  std::ofstream(dir / "FIT.json") << R"({"loops": [{"file": "data/none.csv"}], "fixed": {"k": 1}})";
  const auto r = testing::Run("fit " + (dir / "FIT.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/fixed/k: \"k\" is not allowed"), std::string::npos) << r.output;
  std::ofstream(dir / "FIT.json") << R"({"loops": [{"file": "data/none.csv"}]})";
  const auto r2 = testing::Run("fit " + (dir / "FIT.json").string());
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.output.find("/loops/0/file: \"data/none.csv\" is not allowed"), std::string::npos) << r2.output;
}

}  // namespace
}  // namespace halfcar
