// Sweeps over fields of strings, end to end: the ISO 8608 class, the control law and (as the
// series of the Monte Carlo figures) the actuator law. Every row is checked against
// `halfcar evaluate` / `simulate` of the same design written out by hand, and the values are
// string columns of evaluations.csv.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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


size_t Column(const testing::CsvRows& rows, const std::string& name) {
  const auto at = std::find(rows[0].begin(), rows[0].end(), name);
  EXPECT_NE(at, rows[0].end()) << name;
  return static_cast<size_t>(at - rows[0].begin());
}

json EvaluateSpec(const fs::path& dir, const std::string& name, const json& spec) {
  const auto r = RunHalfcar("evaluate " + testing::WriteJsonFile(dir, name, spec).string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.out);
}

TEST(EnumerationSweep, TheRoadClassIsASweepVariableAndAColumn) {
  const fs::path dir = testing::FreshDir("enum_class");
  const json study = json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/road/iso8608_class", "values": ["B", "C", "D"]},
                  {"path": "/road/speed", "values": [10, 20]}]})");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "classes"));
  const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " -q --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const testing::CsvRows rows = testing::ReadCsv(dir / "out" / "evaluations.csv");
  ASSERT_EQ(rows.size(), 7u);
  const size_t cls = Column(rows, "/road/iso8608_class"), speed = Column(rows, "/road/speed");
  const size_t c = Column(rows, "/road/roughness"), stroke = Column(rows, "/rms/front/suspension_stroke");
  const char* classes[] = {"B", "B", "C", "C", "D", "D"};
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][cls], classes[i - 1]);
    // c = pi n0^2 Gd(n0), Gd(n0) = 16e-6 4^k m^3 (docs/spec.md), k = 1, 2, 3 for B, C, D.
    const double gd = 16e-6 * std::pow(4.0, static_cast<double>((i - 1) / 2 + 1));
    EXPECT_NEAR(std::stod(rows[i][c]), M_PI * 0.01 * gd, 1e-15);
    // The row is the design with that class written into the spec (its roughness removed).
    json spec = testing::SeedSpec();
    spec["road"].erase("roughness");
    spec["road"]["iso8608_class"] = rows[i][cls];
    spec["road"]["speed"] = std::stod(rows[i][speed]);
    const json e = EvaluateSpec(dir, "row" + std::to_string(i) + ".json", spec);
    EXPECT_EQ(std::stod(rows[i][stroke]), e["rms"]["front"]["suspension_stroke"].get<double>()) << i;
  }
  // The same rows on one thread and on two.
  ASSERT_EQ(RunHalfcar("run " + file.string() + " -o " + (dir / "one").string() + " -q --no-plots --threads 1").exit_code, 0);
  testing::CsvRows a = rows, b = testing::ReadCsv(dir / "one" / "evaluations.csv");
  const size_t wall = Column(a, "wall_time");
  for (auto* t : {&a, &b}) {
    for (auto& row : *t) row[wall] = "";
  }
  EXPECT_EQ(a, b);
}

// A roughness sweep: the class each roughness resolves to is a column, the one evaluate names.
TEST(EnumerationSweep, TheResolvedClassOfARoughnessIsAColumn) {
  const fs::path dir = testing::FreshDir("enum_resolved");
  const json study = json::parse(R"({
    "kind": "sweep", "variables": [{"path": "/road/roughness", "values": [2e-6, 1e-5, 1e-4]}]})");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "roughness"));
  ASSERT_EQ(RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " -q --no-plots").exit_code, 0);
  const testing::CsvRows rows = testing::ReadCsv(dir / "out" / "evaluations.csv");
  const size_t cls = Column(rows, "/road/iso8608_class");
  // Gd(n0) = c / (pi n0^2): 6.4e-5, 3.2e-4, 3.2e-3 m^3, in the bands of B, C and E.
  EXPECT_EQ(rows[1][cls], "B");
  EXPECT_EQ(rows[2][cls], "C");
  EXPECT_EQ(rows[3][cls], "E");
  json spec = testing::SeedSpec();
  spec["road"]["roughness"] = 1e-4;
  EXPECT_EQ(EvaluateSpec(dir, "e.json", spec)["road"]["iso8608_class"], "E");
}

// A law sweep: passive and preview_lqr designs side by side; the passive rows have no
// performance index (empty), the controlled ones the value evaluate gives; a figure draws one
// curve per law with the law in words in its legend.
TEST(EnumerationSweep, TheControlLawIsASweepVariableWithTheOutputsOfEachLaw) {
  const fs::path dir = testing::FreshDir("enum_law");
  const json study = json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/road/speed", "values": [10, 20, 30]},
                  {"path": "/control/law", "values": ["passive", "preview_lqr"]}],
    "figures": [{"name": "stroke", "x": "/road/speed", "series": "/control/law",
                 "y": "/performance_index"}]})");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "laws"));
  const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const testing::CsvRows rows = testing::ReadCsv(dir / "out" / "evaluations.csv");
  ASSERT_EQ(rows.size(), 7u);
  const size_t law = Column(rows, "/control/law"), speed = Column(rows, "/road/speed");
  const size_t index = Column(rows, "/performance_index"), controller = Column(rows, "/controller/law");
  const size_t force = Column(rows, "/rms/front/control_force");
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][law], i % 2 == 1 ? "passive" : "preview_lqr");
    EXPECT_EQ(rows[i][controller], rows[i][law]);
    json spec = testing::SeedSpec();
    spec["control"]["law"] = rows[i][law];
    spec["road"]["speed"] = std::stod(rows[i][speed]);
    const json e = EvaluateSpec(dir, "row" + std::to_string(i) + ".json", spec);
    EXPECT_EQ(std::stod(rows[i][force]), e["rms"]["front"]["control_force"].get<double>()) << i;
    if (rows[i][law] == "passive") {
      EXPECT_EQ(rows[i][index], "NaN") << i;
      EXPECT_FALSE(e.contains("performance_index"));
      EXPECT_EQ(std::stod(rows[i][force]), 0.0);
    } else {
      EXPECT_EQ(std::stod(rows[i][index]), e["performance_index"].get<double>()) << i;
    }
  }
  const testing::CsvRows figure = testing::ReadCsv(dir / "out" / "stroke.csv");
  EXPECT_EQ(figure[0], (std::vector<std::string>{"/road/speed",
                                                 "/performance_index @ /control/law=passive",
                                                 "/performance_index @ /control/law=preview_lqr"}));
  const std::string script = testing::ReadWholeFile((dir / "out" / "stroke.gp").string());
  EXPECT_NE(script.find("title 'control law = preview_lqr'"), std::string::npos) << script;
  // The passive curve has nothing to draw and is left out; the figure stands.
  EXPECT_EQ(script.find("title 'control law = passive'"), std::string::npos) << script;
  EXPECT_TRUE(fs::exists(dir / "out" / "stroke.png"));
}

// The actuator law as the series of the Monte Carlo figures: each point is the simulation
// `halfcar simulate` gives with that actuator in the monte_carlo block, bit for bit.
TEST(EnumerationSweep, TheActuatorLawIsTheSeriesOfMonteCarloFigures) {
  const fs::path dir = testing::FreshDir("enum_actuator");
  const json mc = {{"realizations", 2}, {"duration", 3}, {"transient", 0.5}, {"seed", 4}};
  json study = testing::StudyWith(json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/road/speed", "values": [20]}],
    "monte_carlo": {"x": "/road/speed", "x_values": [20], "series": "/monte_carlo/actuator",
                    "series_values": ["active", "semi_active_clipped"],
                    "figures": [{"name": "mc_force", "y": "/rms/front/control_force"}]}})"),
                                   "actuators");
  study["monte_carlo"] = mc;
  const fs::path file = testing::WriteJsonFile(dir, "study.json", study);
  const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " -q --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = ReadJsonFile((dir / "out" / "summary.json").string());
  const json& points = summary["monte_carlo"]["points"];
  ASSERT_EQ(points.size(), 2u);
  const char* laws[] = {"active", "semi_active_clipped"};
  for (size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(points[p]["/monte_carlo/actuator"], laws[p]);
    json spec = testing::SeedSpec();
    spec["road"]["speed"] = 20;
    spec["monte_carlo"] = mc;
    spec["monte_carlo"]["actuator"] = laws[p];
    const auto s = RunHalfcar("simulate " + testing::WriteJsonFile(dir, std::string(laws[p]) + ".json", spec).string() + " --quiet");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(points[p]["result"]["rms"], json::parse(s.out)["rms"]) << laws[p];
  }
  // The clipped actuator applies less force than the active one on the same roads.
  EXPECT_LT(points[1]["result"]["rms"]["front"]["control_force"].get<double>(),
            points[0]["result"]["rms"]["front"]["control_force"].get<double>());
  const testing::CsvRows figure = testing::ReadCsv(dir / "out" / "mc_force.csv");
  EXPECT_EQ(figure[0][1], "/rms/front/control_force equivalent_linear @ /monte_carlo/actuator=active");
}

TEST(EnumerationSweep, BadValuesOfAFieldOfStringsAreOneLineNamingThePath) {
  const fs::path dir = testing::FreshDir("enum_bad");
  struct Case {
    json study;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {json::parse(R"({"kind": "sweep", "variables": [{"path": "/road/iso8608_class", "values": ["C", "I"]}]})"),
       "halfcar run: error: /study/variables/0/values/1: \"I\" is not allowed (expected one of "
       "\"A\", \"B\", \"C\", \"D\", \"E\", \"F\", \"G\", \"H\")\n"},
      {json::parse(R"({"kind": "sweep", "variables": [{"path": "/control/law", "values": [1]}]})"),
       "halfcar run: error: /study/variables/0/values/0: 1 is not allowed (expected one of "
       "\"passive\", \"preview_lqr\")\n"},
      {json::parse(R"({"kind": "optimize", "variables": [{"path": "/road/iso8608_class", "lower": 0, "upper": 1}],
                       "objectives": [{"metric": "/rms/body/heave_acceleration"}]})"),
       "halfcar run: error: /study/variables/0/path: \"/road/iso8608_class\" is not allowed "
       "(expected a numeric field of the design: a field of strings (/road/iso8608_class, "
       "/control/law) can be a sweep variable, not an optimization's)\n"},
      {json::parse(R"({"kind": "sweep", "variables": [{"path": "/road/iso8608_class", "values": ["C"]},
                                                      {"path": "/road/roughness", "values": [1e-5]}]})"),
       "halfcar run: error: /study/variables/1/path: \"/road/roughness\" is not allowed (expected "
       "one of /road/roughness and /road/iso8608_class: the road takes one of the two)\n"},
      {json::parse(R"({"kind": "sweep", "variables": [{"path": "/road/iso8608_class", "values": ["C"]},
                                                      {"path": "/road/speed", "values": [20]}],
                       "figures": [{"name": "f", "x": "/road/iso8608_class", "y": "/rms/front/tyre_deflection"}]})"),
       "halfcar run: error: /study/figures/0/x: \"/road/iso8608_class\" is not allowed (expected a "
       "numeric variable (a variable of strings can be the series))\n"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = testing::WriteJsonFile(dir, "bad" + std::to_string(i) + ".json", testing::StudyWith(cases[i].study));
    const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / ("out" + std::to_string(i))).string());
    EXPECT_EQ(r.exit_code, 2) << i;
    EXPECT_EQ(r.err, cases[i].expected) << i;
  }
  // preview_lqr on a passive base without weights: the design reader's message, at the value.
  json passive = testing::StudyWith(json::parse(R"({"kind": "sweep",
      "variables": [{"path": "/control/law", "values": ["passive", "preview_lqr"]}]})"));
  passive["control"] = {{"law", "passive"}};
  const auto r = RunHalfcar("run " + testing::WriteJsonFile(dir, "weights.json", passive).string() + " -o " + (dir / "w").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("halfcar run: error: /study/variables/0/values/1: \"preview_lqr\" is not "
                        "allowed (expected a value the design accepts at /control/law (/control/weights: ",
                        0),
            0u)
      << r.err;
}

}  // namespace
}  // namespace halfcar
