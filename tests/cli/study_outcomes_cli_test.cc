// What `halfcar run` tells a user about the outcome of a study, end to end: a study without a
// feasible design ends with exit 5 and says so; evaluations.csv has a units companion; the
// default thread count is the machine's; mistyped paths and metrics get a "did you mean".
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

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


size_t Lines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

// The column of `name` in a CSV header row.
size_t Column(const testing::CsvRows& rows, const std::string& name) {
  const auto at = std::find(rows[0].begin(), rows[0].end(), name);
  EXPECT_NE(at, rows[0].end()) << name;
  return static_cast<size_t>(at - rows[0].begin());
}

// A damping optimization whose stroke limit (1 mm; the seed's rms front stroke is about
// 8 mm) no design meets.
json InfeasibleOptimize() {
  return json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.001}],
    "optimizer": {"library": "nlopt", "algorithm": "LN_COBYLA", "max_evaluations": 12}})");
}

TEST(StudyOutcomes, AnInfeasibleOptimizationExitsFiveAndMarksItsBestDesign) {
  const fs::path dir = testing::FreshDir("outcome_infeasible");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(InfeasibleOptimize(), "damper"));
  const fs::path out = dir / "out";
  const auto r = RunHalfcar("run " + file.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 5) << r.err;
  // One line says it plainly, with the violation; the convergence figure says why it is not
  // drawn (its curve would be all NaN) instead of failing in gnuplot.
  EXPECT_NE(r.err.find("halfcar run: damper: infeasible: no feasible design: no evaluation met "
                       "the constraints"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("/rms/front/suspension_stroke = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" m above its max 0.001 m (scaled violation "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("halfcar run: warning: convergence.png: not drawn: no evaluation met the "
                       "constraints"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("gnuplot failed"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 2u) << r.err;
  EXPECT_FALSE(fs::exists(out / "convergence.png"));
  EXPECT_TRUE(fs::exists(out / "convergence.csv"));

  const json summary = ReadJsonFile((out / "summary.json").string());
  EXPECT_EQ(summary["feasible"], false);
  EXPECT_EQ(summary["result"]["best"]["feasible"], false);
  EXPECT_EQ(summary["result"]["success"], false);
  EXPECT_NE(summary["infeasible"].get<std::string>().find("no feasible design"), std::string::npos);

  // best_design.json is marked, and its violation is that of the design it holds: evaluated
  // again by `halfcar evaluate` (which takes the marked file as it is), the stroke gives the
  // same scaled violation (stroke - 0.001) / 0.001.
  const json best = ReadJsonFile((out / "best_design.json").string());
  EXPECT_EQ(best["feasible"], false);
  const double violation = best["constraint_violation"].get<double>();
  EXPECT_GT(violation, 1.0);
  const auto e = RunHalfcar("evaluate " + (out / "best_design.json").string());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const double stroke = json::parse(e.out)["rms"]["front"]["suspension_stroke"].get<double>();
  EXPECT_NEAR(violation, (stroke - 0.001) / 0.001, 1e-12 * violation);
  EXPECT_EQ(summary["result"]["best"]["constraint_violation"].get<double>(), violation);
  // It is the least violation of every evaluation the run made (evaluations.csv).
  const testing::CsvRows rows = testing::ReadCsv(out / "evaluations.csv");
  const size_t s = Column(rows, "/rms/front/suspension_stroke"), f = Column(rows, "feasible");
  double least = 1e300;
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][f], "false") << i;
    least = std::min(least, std::stod(rows[i][s]));
  }
  EXPECT_EQ(least, stroke);
}

TEST(StudyOutcomes, AFeasibleOptimizationExitsZeroAndSaysItIsFeasible) {
  const fs::path dir = testing::FreshDir("outcome_feasible");
  json study = InfeasibleOptimize();
  study["constraints"][0]["max"] = 0.02;
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "damper"));
  const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json best = ReadJsonFile((dir / "out" / "best_design.json").string());
  EXPECT_EQ(best["feasible"], true);
  EXPECT_EQ(best["constraint_violation"], 0.0);
  EXPECT_EQ(ReadJsonFile((dir / "out" / "summary.json").string())["feasible"], true);
  EXPECT_TRUE(fs::exists(dir / "out" / "convergence.png"));
}

// A sweep whose every point breaks the constraint: exit 5, and best_design.json is the point
// of least violation (a sweep with objectives otherwise writes the best feasible one).
TEST(StudyOutcomes, AnInfeasibleSweepWritesItsLeastInfeasiblePoint) {
  const fs::path dir = testing::FreshDir("outcome_sweep");
  const json study = json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/vehicle/front/damping", "values": [500, 1500, 3000]}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.001}]})");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "sweep"));
  const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("halfcar run: sweep: infeasible: no feasible design"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  const testing::CsvRows rows = testing::ReadCsv(dir / "out" / "evaluations.csv");
  const size_t s = Column(rows, "/rms/front/suspension_stroke"), c = Column(rows, "/vehicle/front/damping");
  size_t least = 1;
  for (size_t i = 2; i < rows.size(); ++i) {
    if (std::stod(rows[i][s]) < std::stod(rows[least][s])) least = i;
  }
  const json best = ReadJsonFile((dir / "out" / "best_design.json").string());
  EXPECT_EQ(best["feasible"], false);
  EXPECT_EQ(best["vehicle"]["front"]["damping"].get<double>(), std::stod(rows[least][c]));
  const json summary = ReadJsonFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(summary["least_infeasible"]["design"]["vehicle"]["front"]["damping"],
            best["vehicle"]["front"]["damping"]);
}

// evaluations_units.csv names each column's unit in evaluations.csv's order; the units agree
// with the evaluate document's own "units" of the same design (another route from the output
// table) and with the design fields' units.
TEST(StudyOutcomes, EvaluationsCsvHasAUnitsCompanion) {
  const fs::path dir = testing::FreshDir("outcome_units");
  const json study = json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/road/speed", "values": [10, 20]},
                  {"path": "/vehicle/front/damping", "values": [1000]}]})");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "units"));
  const auto r = RunHalfcar("run " + file.string() + " -o " + (dir / "out").string() + " --quiet --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const testing::CsvRows rows = testing::ReadCsv(dir / "out" / "evaluations.csv");
  const testing::CsvRows units = testing::ReadCsv(dir / "out" / "evaluations_units.csv");
  ASSERT_EQ(units.size(), rows[0].size() + 1);
  EXPECT_EQ(units[0], (std::vector<std::string>{"column", "unit"}));
  json spec = testing::SeedSpec();
  spec["road"]["speed"] = 10;
  spec["vehicle"]["front"]["damping"] = 1000;
  const auto e = RunHalfcar("evaluate " + testing::WriteJsonFile(dir, "first.json", spec).string());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json document_units = json::parse(e.out)["units"];
  size_t checked = 0;
  for (size_t c = 0; c < rows[0].size(); ++c) {
    const std::string& name = rows[0][c];
    ASSERT_EQ(units[c + 1][0], name);
    const std::string unit = units[c + 1].size() > 1 ? units[c + 1][1] : "";
    if (document_units.contains(name)) {
      EXPECT_EQ(unit, document_units[name].get<std::string>()) << name;
      ++checked;
    }
  }
  EXPECT_GT(checked, 40u);
  EXPECT_EQ(units[Column(rows, "/road/speed") + 1][1], "m/s");
  EXPECT_EQ(units[Column(rows, "/vehicle/front/damping") + 1][1], "N s/m");
  EXPECT_EQ(units[Column(rows, "wall_time") + 1][1], "s");
  EXPECT_EQ(units[Column(rows, "/comfort/cg/reaction") + 1].size(), 1u);  // text: no unit

  // summary.json's units: every pointer column with a unit, and nothing else.
  const json summary_units = ReadJsonFile((dir / "out" / "summary.json").string())["units"];
  size_t with_unit = 0;
  for (size_t c = 1; c < units.size(); ++c) {
    const std::string& name = units[c][0];
    if (name.front() != '/' || units[c].size() < 2 || units[c][1].empty()) continue;
    ++with_unit;
    ASSERT_TRUE(summary_units.contains(name)) << name;
    EXPECT_EQ(summary_units[name], units[c][1]) << name;
  }
  EXPECT_EQ(summary_units.size(), with_unit);
  EXPECT_EQ(summary_units["/road/speed"], "m/s");
}

// `threads` defaults to the machine's hardware threads (summary.json records it), and the
// results are those of one thread, bit for bit.
TEST(StudyOutcomes, StudiesDefaultToAllHardwareThreads) {
  const fs::path dir = testing::FreshDir("outcome_threads");
  const json study = json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/road/speed", "values": [10, 15, 20, 25, 30]},
                  {"path": "/control/preview_distance", "values": [0, 1, 2]}]})");
  const fs::path file = testing::WriteJsonFile(dir, "study.json", testing::StudyWith(study, "threads"));
  ASSERT_EQ(RunHalfcar("run " + file.string() + " -o " + (dir / "default").string() + " -q --no-plots").exit_code, 0);
  ASSERT_EQ(RunHalfcar("run " + file.string() + " -o " + (dir / "one").string() + " -q --no-plots --threads 1").exit_code, 0);
  const json summary = ReadJsonFile((dir / "default" / "summary.json").string());
  EXPECT_EQ(summary["parallel"]["threads_per_rank"].get<unsigned>(),
            std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(ReadJsonFile((dir / "one" / "summary.json").string())["parallel"]["threads_per_rank"], 1);
  testing::CsvRows a = testing::ReadCsv(dir / "default" / "evaluations.csv");
  testing::CsvRows b = testing::ReadCsv(dir / "one" / "evaluations.csv");
  const size_t wall = Column(a, "wall_time");
  for (auto* t : {&a, &b}) {
    for (auto& row : *t) row[wall] = "";
  }
  EXPECT_EQ(a, b);
  // The study's own `threads` still decides when given, 0 included.
  json two = testing::StudyWith(study, "threads");
  two["study"]["threads"] = 2;
  ASSERT_EQ(RunHalfcar("run " + testing::WriteJsonFile(dir, "two.json", two).string() + " -o " + (dir / "two").string() + " -q --no-plots").exit_code, 0);
  EXPECT_EQ(ReadJsonFile((dir / "two" / "summary.json").string())["parallel"]["threads_per_rank"], 2);
}

TEST(StudyOutcomes, MistypedPathsAndMetricsGetTheClosestThatExists) {
  const fs::path dir = testing::FreshDir("outcome_did_you_mean");
  json variable = testing::StudyWith(json::parse(R"({"kind": "sweep",
      "variables": [{"path": "/vehicle/front/damper", "values": [1000]}]})"));
  auto r = RunHalfcar("run " + testing::WriteJsonFile(dir, "variable.json", variable).string() + " -o " + (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("halfcar run: error: /study/variables/0/path: \"/vehicle/front/damper\" is "
                        "not allowed (expected a pointer to a numeric field of the design; did you "
                        "mean \"/vehicle/front/damping\"? /vehicle/front has cg_distance, "
                        "unsprung_mass, tyre_stiffness, damping, stiffness, alpha, bouc_wen/A",
                        0),
            0u)
      << r.err;
  EXPECT_EQ(Lines(r.err), 1u);
  // A parent that does not exist: the closest pointer still.
  variable["study"]["variables"][0]["path"] = "/vehicle/frnt/damping";
  r = RunHalfcar("run " + testing::WriteJsonFile(dir, "parent.json", variable).string() + " -o " + (dir / "b").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean \"/vehicle/front/damping\"?"), std::string::npos) << r.err;

  // A metric at a body point the design has under another name: the closest, and the places.
  json metric = testing::StudyWith(json::parse(R"({"kind": "sweep",
      "variables": [{"path": "/road/speed", "values": [20]}],
      "objectives": [{"metric": "/comfort/drivers/total_value"}]})"));
  metric["vehicle"]["points"] = json::parse(R"([{"name": "driver", "x": -0.3}, {"name": "rear_seat", "x": -1.2}])");
  r = RunHalfcar("run " + testing::WriteJsonFile(dir, "metric.json", metric).string() + " -o " + (dir / "c").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "halfcar run: error: /study/objectives/0/metric: \"/comfort/drivers/total_value\" "
                   "is not allowed (expected a JSON Pointer to a number in the evaluate output "
                   "(e.g. /rms/body/heave_acceleration, /rms/front/tyre_deflection, "
                   "/performance_index); did you mean \"/comfort/driver/total_value\"? "
                   "/comfort/<place>/total_value exists for cg, driver, rear_seat; halfcar "
                   "outputs lists every output)\n");
  // A label is no metric, and says so.
  metric["study"]["objectives"][0]["metric"] = "/comfort/driver/reaction";
  r = RunHalfcar("run " + testing::WriteJsonFile(dir, "label.json", metric).string() + " -o " + (dir / "d").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/comfort/<place>/reaction is a label (a column of evaluations.csv), not a number"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "c" / "summary.json"));
}

}  // namespace
}  // namespace halfcar
