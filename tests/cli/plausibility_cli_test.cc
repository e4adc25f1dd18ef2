// Plausibility warnings, end to end: a design or fit that is valid but looks like a unit
// mistake, or whose results lie where the model no longer describes the car, is computed as
// asked, with one line per warning in the document's `warnings` and on stderr. The seed
// design, plausible in every respect, gets none (so the checks are not always on).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "spec/json_reader.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunHalfcar;


struct Evaluated {
  int exit_code;
  json document;
  std::vector<std::string> stderr_lines;
};

Evaluated Evaluate(const fs::path& dir, const std::string& name, const json& spec) {
  const auto r = RunHalfcar("evaluate " + testing::WriteJsonFile(dir, name, spec).string());
  Evaluated e{r.exit_code, r.exit_code == 0 ? json::parse(r.out) : json(), {}};
  std::stringstream lines(r.err);
  for (std::string line; std::getline(lines, line);) e.stderr_lines.push_back(line);
  return e;
}

// The document's warnings are the stderr lines, one each, in order.
void ExpectWarningsOnStderr(const Evaluated& e) {
  ASSERT_EQ(e.stderr_lines.size(), e.document["warnings"].size());
  for (size_t i = 0; i < e.stderr_lines.size(); ++i) {
    EXPECT_EQ(e.stderr_lines[i], "halfcar evaluate: warning: " + e.document["warnings"][i].get<std::string>());
  }
}

bool HasWarning(const json& document, const std::string& part) {
  for (const auto& w : document["warnings"]) {
    if (w.get<std::string>().find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(Plausibility, ThePlausibleSeedDesignHasNoWarnings) {
  const fs::path dir = testing::FreshDir("plausible_seed");
  const Evaluated e = Evaluate(dir, "seed.json", testing::SeedSpec());
  ASSERT_EQ(e.exit_code, 0);
  EXPECT_EQ(e.document["warnings"], json::array());
  EXPECT_TRUE(e.stderr_lines.empty());
}

TEST(Plausibility, UnitMistakesOfTheRoadAreWarnedOf) {
  const fs::path dir = testing::FreshDir("plausible_road");
  // Beyond class H's band (c > 0.0165 m): still computed, still named "H", but said.
  json spec = testing::SeedSpec();
  spec["road"]["roughness"] = 0.032;
  Evaluated e = Evaluate(dir, "h.json", spec);
  ASSERT_EQ(e.exit_code, 0);
  EXPECT_EQ(e.document["road"]["iso8608_class"], "H");
  EXPECT_TRUE(HasWarning(e.document, "road roughness c = 0.032 m is beyond class H's band (c < 0.0165 m) of ISO 8608"))
      << e.document["warnings"].dump();
  ExpectWarningsOnStderr(e);
  // Class C's Gd(n0) given as c: the message names class C's c = pi 0.01 256e-6 = 8.04e-6 m.
  spec["road"]["roughness"] = 256e-6;
  e = Evaluate(dir, "gd.json", spec);
  EXPECT_EQ(e.document["warnings"][0],
            "road roughness c = 0.000256 m is class C's Gd(n0) in m^3, not its c = pi n0^2 Gd(n0) "
            "= 8.04e-06 m: give \"iso8608_class\": \"C\" or that c");
  // A speed meant as km/h.
  spec = testing::SeedSpec();
  spec["road"]["speed"] = 108;
  e = Evaluate(dir, "kmh.json", spec);
  EXPECT_EQ(e.document["warnings"][0],
            "speed 108 m/s (389 km/h) is above 70 m/s: was it given in km/h? The spec takes m/s "
            "(108 km/h is 30 m/s)");
  ExpectWarningsOnStderr(e);
  // Just inside the thresholds: no warning.
  spec["road"]["speed"] = 70;
  spec["road"]["roughness"] = 0.0164;
  // (The ride on such a road is another matter: the tyres leave it, and the total value says so.)
  const json edge = Evaluate(dir, "edge.json", spec).document;
  EXPECT_FALSE(HasWarning(edge, "road roughness c =")) << edge["warnings"].dump();
  EXPECT_FALSE(HasWarning(edge, "km/h"));
  EXPECT_TRUE(HasWarning(edge, "tyre off the road"));
  EXPECT_TRUE(HasWarning(edge, "ISO 2631-1 total value ")) << edge["warnings"].dump();
  EXPECT_TRUE(HasWarning(edge, " m/s^2 at the centre of gravity is above 5 m/s^2, beyond any road vehicle's ride"));
}

// Results beyond the model: a car on its bump stops (a rattle space below the rms stroke) and
// a spring near its hysteretic bound. The thresholds are checked against the document's own
// numbers.
TEST(Plausibility, ResultsBeyondTheModelAreWarnedOf) {
  const fs::path dir = testing::FreshDir("plausible_results");
  json spec = testing::SeedSpec();
  spec["vehicle"]["front"]["rattle_space"] = 0.004;  // half the rms front stroke
  Evaluated e = Evaluate(dir, "stops.json", spec);
  ASSERT_EQ(e.exit_code, 0);
  const double p = e.document["working_space"]["front"]["exceedance_probability"].get<double>();
  ASSERT_GT(p, 0.10);
  EXPECT_TRUE(HasWarning(e.document, "front suspension stroke beyond its rattle space")) << e.document["warnings"].dump();
  EXPECT_TRUE(HasWarning(e.document, "the car would ride on its bump stops"));
  spec["vehicle"]["front"]["rattle_space"] = 0.03;
  e = Evaluate(dir, "room.json", spec);
  EXPECT_LT(e.document["working_space"]["front"]["exceedance_probability"].get<double>(), 0.10);
  EXPECT_EQ(e.document["warnings"], json::array());

  // A Bouc-Wen law with a small bound z_u = (A / (beta + gamma))^(1/n) = 0.5 mm.
  spec = testing::SeedSpec();
  for (const char* axle : {"front", "rear"}) {
    spec["vehicle"][axle]["bouc_wen"] = {{"A", 1.0}, {"beta", 1000.0}, {"gamma", 1000.0}, {"n", 1.0}};
  }
  e = Evaluate(dir, "saturated.json", spec);
  ASSERT_EQ(e.exit_code, 0);
  ASSERT_GT(e.document["linearization"]["front"]["saturation"].get<double>(), 0.5);
  EXPECT_TRUE(HasWarning(e.document, "front spring saturation 0.627 (its rms hysteretic displacement over "
                                     "the largest it can have) is above 0.5"))
      << e.document["warnings"].dump();
  EXPECT_TRUE(HasWarning(e.document, "check the design with halfcar simulate"));
  ExpectWarningsOnStderr(e);
  // The seed's own law (saturation below 0.01) has none: ThePlausibleSeedDesignHasNoWarnings.
}

// A study gives its first design's warnings, and the first implausible value of a variable.
TEST(Plausibility, AStudySaysWhereItsImplausibleValuesAre) {
  const fs::path dir = testing::FreshDir("plausible_study");
  const json study = testing::StudyWith(json::parse(R"({"kind": "sweep",
      "variables": [{"path": "/road/speed", "values": [20, 30, 108, 120]}]})"), "speeds");
  const auto r = RunHalfcar("run " + testing::WriteJsonFile(dir, "study.json", study).string() + " -o " +
                            (dir / "out").string() + " -q --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "halfcar run: warning: /study/variables/0/values/2: speed 108 m/s (389 km/h) is "
                   "above 70 m/s: was it given in km/h? The spec takes m/s (108 km/h is 30 m/s)\n");
  const json summary = ReadJsonFile((dir / "out" / "summary.json").string());
  ASSERT_EQ(summary["warnings"].size(), 1u);
}

// Loops recorded in millimetres fit as well as in metres, to a stiffness 1000 times too small:
// the fit says so, and the loops in metres give no such warning.
TEST(Plausibility, AFitOfLoopsInMillimetresIsWarnedOf) {
  const fs::path dir = testing::FreshDir("plausible_fit");
  const std::string loop = testing::SourceDir() + "/data/fit/loop_10mm_1Hz.csv";
  std::ifstream in(loop);
  std::ofstream mm(dir / "loop_mm.csv");
  std::string line;
  std::getline(in, line);
  mm << line << "\n";
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    mm << line.substr(0, a) << "," << std::stod(line.substr(a + 1, b - a - 1)) * 1000 << line.substr(b) << "\n";
  }
  mm.close();
  for (const bool millimetres : {true, false}) {
    const json fit = {{"loops", {{{"file", millimetres ? (dir / "loop_mm.csv").string() : loop}}}},
                      {"fixed", {{"A", 1.0}}}, {"bounds", {{"n", {1, 4}}}}};
    const fs::path file = testing::WriteJsonFile(dir, millimetres ? "mm.json" : "m.json", fit);
    const auto r = RunHalfcar("fit " + file.string() + " --no-plots");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json result = json::parse(r.out);
    const double k = result["suspension"]["stiffness"].get<double>();
    bool displacement = false, stiffness = false;
    for (const auto& w : result["warnings"]) {
      const std::string text = w.get<std::string>();
      displacement = displacement || text.find("is it in mm? The fit takes metres") != std::string::npos;
      stiffness = stiffness || text.find("N/m is below 1000 N/m") != std::string::npos;
      EXPECT_NE(r.err.find("halfcar fit: warning: " + text), std::string::npos) << text;
    }
    EXPECT_EQ(displacement, millimetres) << result["warnings"].dump();
    EXPECT_EQ(stiffness, millimetres) << k;
    if (millimetres) {
      EXPECT_LT(k, 1000.0);
      EXPECT_GT(result["overall"]["r2"].get<double>(), 0.99);  // a good fit, wrong units
    }
  }
}

}  // namespace
}  // namespace halfcar
