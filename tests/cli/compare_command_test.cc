// `halfcar compare`, end to end: designs side by side, each value the one `halfcar evaluate`
// (or simulate) gives it, the changes recomputed here from the values, Markdown on stdout and
// the same table as CSV; bad inputs are one line naming them, exit 2.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "spec/json_pointer.h"
#include "spec/json_reader.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunHalfcar;


std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(CompareCommand, PassiveAgainstActiveSideBySide) {
  const fs::path dir = testing::FreshDir("compare");
  json active = testing::SeedSpec();
  active["vehicle"]["points"] = json::parse(R"([{"name": "driver", "x": -0.3}])");
  active["vehicle"]["front"]["rattle_space"] = 0.03;
  json passive = active;
  passive["control"]["law"] = "passive";
  const fs::path a = testing::WriteJsonFile(dir, "active.json", active), p = testing::WriteJsonFile(dir, "passive.json", passive);
  // The second as an evaluate result, taken as it is.
  const auto e = RunHalfcar("evaluate " + p.string() + " -o " + (dir / "passive_result.json").string());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const fs::path csv = dir / "table.csv";
  const auto r = RunHalfcar("compare " + a.string() + " " + (dir / "passive_result.json").string() +
                            " --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json first = json::parse(RunHalfcar("evaluate " + a.string()).out);
  const json second = ReadJsonFile((dir / "passive_result.json").string());

  const testing::CsvRows rows = testing::ReadCsv(csv);
  ASSERT_EQ(rows[0], (std::vector<std::string>{"output", "label", "unit", a.string(),
                                               (dir / "passive_result.json").string(),
                                               (dir / "passive_result.json").string() + " change [%]"}));
  std::vector<std::string> outputs;
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::string& pointer = rows[i][0];
    outputs.push_back(pointer);
    const double x = *ReadMetric(first, pointer), y = *ReadMetric(second, pointer);
    EXPECT_EQ(std::stod(rows[i][3]), x) << pointer;
    EXPECT_EQ(std::stod(rows[i][4]), y) << pointer;
    if (x != 0) {
      EXPECT_NEAR(std::stod(rows[i][5]), 100 * (y - x) / x, 1e-10 * std::max(1.0, std::abs(100 * (y - x) / x)))
          << pointer;
    } else {
      EXPECT_EQ(rows[i].size(), 5u) << pointer;  // no change against a first of 0
    }
    EXPECT_EQ(rows[i][2], first["units"][pointer]) << pointer;
  }
  // The measures the issue of a ride engineer's comparison asks for, in this order.
  const std::vector<std::string> expected = {
      "/comfort/cg/total_value", "/comfort/driver/total_value", "/rms/body/heave_acceleration",
      "/road_holding/front/dynamic_load_coefficient", "/road_holding/rear/dynamic_load_coefficient",
      "/working_space/front/exceedance_probability", "/working_space/front/bump_stop_hits_per_km",
      "/rms/front/suspension_stroke", "/rms/rear/suspension_stroke", "/rms/front/tyre_deflection",
      "/rms/rear/tyre_deflection", "/rms/front/control_force", "/rms/rear/control_force"};
  EXPECT_EQ(outputs, expected);

  // Markdown: a header, the rule, one row per measure; the passive design's control force is 0,
  // -100 % of the active one's.
  const std::vector<std::string> md = Lines(r.out);
  ASSERT_EQ(md.size(), expected.size() + 2);
  EXPECT_EQ(md[0], "| measure | unit | " + a.string() + " | " + (dir / "passive_result.json").string() + " |");
  EXPECT_EQ(md[1], "|---|---|---:|---:|");
  char cell[64];
  std::snprintf(cell, sizeof cell, "%.4g", first["rms"]["rear"]["control_force"].get<double>());
  EXPECT_EQ(md.back(), "| rms rear control force | N | " + std::string(cell) + " | 0 (-100.0 %) |");
  EXPECT_EQ(md[2].rfind("| ISO 2631-1 total value at the centre of gravity | m/s² | ", 0), 0u) << md[2];
}

// A study's results folder stands for its best design, a simulate result for its Monte Carlo
// values.
TEST(CompareCommand, AStudyFolderAndASimulateResultAreDesignsToo) {
  const fs::path dir = testing::FreshDir("compare_kinds");
  const json study = testing::StudyWith(json::parse(R"({"kind": "sweep",
      "variables": [{"path": "/control/preview_distance", "values": [0, 1]}],
      "objectives": [{"metric": "/rms/body/heave_acceleration"}]})"), "best");
  ASSERT_EQ(RunHalfcar("run " + testing::WriteJsonFile(dir, "study.json", study).string() + " -o " + (dir / "study").string() +
                       " -q --no-plots").exit_code, 0);
  json spec = testing::SeedSpec();
  spec["monte_carlo"] = {{"realizations", 2}, {"duration", 2}, {"transient", 0.5}};
  const fs::path mc = dir / "mc.json";
  ASSERT_EQ(RunHalfcar("simulate " + testing::WriteJsonFile(dir, "spec.json", spec).string() + " --quiet -o " + mc.string()).exit_code, 0);
  const fs::path csv = dir / "t.csv";
  const auto r = RunHalfcar("compare " + (dir / "study").string() + " " + mc.string() + " --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const testing::CsvRows rows = testing::ReadCsv(csv);
  const json best = json::parse(RunHalfcar("evaluate " + (dir / "study" / "best_design.json").string()).out);
  const json simulated = ReadJsonFile(mc.string());
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::stod(rows[i][3]), *ReadMetric(best, rows[i][0])) << rows[i][0];
    EXPECT_EQ(std::stod(rows[i][4]), *ReadMetric(simulated, rows[i][0])) << rows[i][0];
  }
}

TEST(CompareCommand, BadInputsAreOneLineNamingThem) {
  const fs::path dir = testing::FreshDir("compare_bad");
  const std::string seed = testing::StudiesDir() + "/seed_vehicle.json";
  const struct {
    std::string args, expected;
  } cases[] = {
      {seed, "halfcar compare: error: inputs: 1 is not allowed (expected two or more designs to compare)\n"},
      {seed + " " + testing::StudiesDir() + "/seed_paper.json",
       "halfcar compare: error: " + testing::StudiesDir() +
           "/seed_paper.json: a study, not a design: compare its results folder or its best_design.json\n"},
      {seed + " " + (dir / "nope.json").string(),
       "halfcar compare: error: " + (dir / "nope.json").string() + ": cannot open file (missing or unreadable)\n"},
      {seed + " " + dir.string(),
       "halfcar compare: error: " + dir.string() +
           ": a folder without best_design.json (expected a design spec, a result of evaluate or "
           "simulate, or a study's results folder with a best design)\n"},
  };
  for (const auto& c : cases) {
    const auto r = RunHalfcar("compare " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err, c.expected);
    EXPECT_EQ(r.out, "");
  }
  json bad = testing::SeedSpec();
  bad["vehicle"]["front"]["damping"] = -5;
  const auto r = RunHalfcar("compare " + seed + " " + testing::WriteJsonFile(dir, "bad.json", bad).string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("halfcar compare: error: /vehicle/front/damping: -5 is not allowed", 0), 0u) << r.err;
}

}  // namespace
}  // namespace halfcar
