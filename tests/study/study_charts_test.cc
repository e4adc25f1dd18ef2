// The report's charts as Vega-Lite specs: one per figure of the study, their data rows
// counted against the folder's CSV files, every axis with its unit, and the Monte Carlo
// verification's points with their error bars where verification.csv exists.
#include "study/study_charts.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const fs::path kResults = fs::path(HALFCAR_SOURCE_DIR) / "results";

const json* Layer(const json& spec, const std::string& name) {
  for (const auto& layer : spec["layer"]) {
    if (layer.value("name", "") == name) return &layer;
  }
  return nullptr;
}
size_t Rows(const json& spec, const std::string& name) {
  const json* layer = Layer(spec, name);
  if (!layer) return 0;
  const json& data = layer->contains("data") ? (*layer)["data"] : spec["data"];
  return data["values"].size();
}
size_t FiniteCells(const testing::CsvRows& csv, size_t from) {
  size_t n = 0;
  for (size_t r = 1; r < csv.size(); ++r) {
    for (size_t c = from; c < csv[r].size(); ++c) n += std::isfinite(std::strtod(csv[r][c].c_str(), nullptr)) ? 1 : 0;
  }
  return n;
}
std::vector<json> ChartsOf(const std::string& study) { return StudyCharts(ReadStudyFolder(kResults / study)); }

TEST(StudyCharts, TheSweepDrawsEveryFigureWithItsCsvValuesAndUnits) {
  const std::vector<json> charts = ChartsOf("seed_paper");
  ASSERT_EQ(charts.size(), 12u);  // 7 figures, 4 Monte Carlo figures, the road PSD
  for (const json& spec : charts) {
    const std::string source = spec["usermeta"]["halfcar"]["source"];
    const testing::CsvRows csv = testing::ReadCsv(kResults / "seed_paper" / (source + ".csv"));
    const std::string kind = spec["usermeta"]["halfcar"]["kind"];
    EXPECT_EQ(spec["$schema"], "https://vega.github.io/schema/vega-lite/v5.json");
    if (kind == "sweep") {
      EXPECT_EQ(Rows(spec, "points"), FiniteCells(csv, 1)) << source;
      EXPECT_EQ(Rows(spec, "lines"), FiniteCells(csv, 1)) << source;
    } else if (kind == "monte_carlo") {
      EXPECT_EQ(Rows(spec, "monte_carlo"), (csv.size() - 1) * 2) << source;  // two series
      // The error bars are 2 standard errors, as the _2se.csv beside it has them.
      const testing::CsvRows two = testing::ReadCsv(kResults / "seed_paper" / (source + "_2se.csv"));
      const json& first = (*Layer(spec, "monte_carlo_error"))["data"]["values"][0];
      EXPECT_NEAR(first["hi"].get<double>() - first["monte_carlo"].get<double>(), std::stod(two[1][4]), 1e-12) << source;
    } else {
      EXPECT_EQ(kind, "psd");
      EXPECT_EQ(Rows(spec, "psd"), 2 * (csv.size() - 1));
    }
  }
  // The labels the study gave, and the quantity and unit of those it left to their default.
  EXPECT_EQ(charts[0]["layer"][0]["encoding"]["x"]["title"], "preview distance P_d [m]");
  EXPECT_EQ(charts[7]["layer"][0]["encoding"]["color"]["title"], "P_d [m]");
}

TEST(StudyCharts, TheParetoChartHasTheFrontTheKneeAndTheCloudOfEvaluations) {
  const std::vector<json> charts = ChartsOf("comfort_vs_road_holding");
  ASSERT_EQ(charts.size(), 1u);
  const json& spec = charts[0];
  EXPECT_TRUE(spec["usermeta"]["halfcar"]["select"].get<bool>());
  const testing::CsvRows front = testing::ReadCsv(kResults / "comfort_vs_road_holding" / "pareto.csv");
  const testing::CsvRows all = testing::ReadCsv(kResults / "comfort_vs_road_holding" / "evaluations.csv");
  EXPECT_EQ(Rows(spec, "front"), front.size() - 1);
  EXPECT_EQ(Rows(spec, "knee"), 1u);
  EXPECT_EQ(Rows(spec, "evaluations"), all.size() - 1);  // none failed
  EXPECT_EQ(Layer(spec, "verification"), nullptr);
  const json& point = (*Layer(spec, "front"))["data"]["values"][3];
  EXPECT_EQ(point["x"].get<double>(), std::stod(front[4][4]));
  EXPECT_EQ(point["c3"].get<double>(), std::stod(front[4][3]));
  // Each front point knows its evaluation: the row of evaluations.csv with its variables.
  const auto& row = all[1 + point["evaluation"].get<size_t>()];
  for (size_t c = 0; c < 4; ++c) EXPECT_EQ(row[1 + c], front[4][c]);
  const json& x = (*Layer(spec, "front"))["encoding"]["x"];
  EXPECT_EQ(x["title"], "rms heave acceleration at the centre of gravity [m/s²]");
  const json& tooltip = (*Layer(spec, "front"))["encoding"]["tooltip"];
  EXPECT_EQ(tooltip[1]["title"], "front tyre deflection weight [1/m²]");
}

TEST(StudyCharts, AVerificationAddsItsMonteCarloPointsWithErrorBars) {
  const fs::path dir = testing::FreshDir("verified");
  for (const auto& e : fs::directory_iterator(kResults / "comfort_vs_road_holding")) {
    fs::copy_file(e.path(), dir / e.path().filename());
  }
  fs::copy_file(fs::path(HALFCAR_SOURCE_DIR) / "tests/report/fixtures/verification.csv", dir / "verification.csv");
  const std::vector<json> charts = StudyCharts(ReadStudyFolder(dir));
  const testing::CsvRows v = testing::ReadCsv(dir / "verification.csv");
  ASSERT_EQ(Rows(charts[0], "verification"), v.size() - 1);
  ASSERT_EQ(Rows(charts[0], "verification_x_error"), v.size() - 1);
  // The knee's row: x is the simulated heave acceleration, its bar 2 standard errors each way.
  const json& knee = (*Layer(charts[0], "verification"))["data"]["values"][1];
  const size_t mc = std::find(v[0].begin(), v[0].end(), "/rms/body/heave_acceleration monte_carlo") - v[0].begin();
  EXPECT_EQ(knee["design"], "knee");
  EXPECT_EQ(knee["x"].get<double>(), std::stod(v[2][mc]));
  EXPECT_NEAR(knee["x_hi"].get<double>() - knee["x_lo"].get<double>(), 4 * std::stod(v[2][mc + 1]), 1e-15);

  // A sweep figure takes the verified points at its x and series values.
  const fs::path sweep = testing::FreshDir("verified_sweep");
  for (const auto& e : fs::directory_iterator(kResults / "seed_paper")) fs::copy_file(e.path(), sweep / e.path().filename());
  std::ofstream(sweep / "verification.csv")
      << "design,/road/speed,/control/preview_distance,/rms/front/tyre_deflection monte_carlo,"
         "/rms/front/tyre_deflection monte_carlo_stderr\nA,20,2,0.004,0.00001\nB,30,0,0.005,0.00002\n";
  for (const json& spec : StudyCharts(ReadStudyFolder(sweep))) {
    if (spec["name"] != "fig03_front_tyre_deflection") {
      EXPECT_EQ(Layer(spec, "verification"), nullptr) << spec["name"];
      continue;
    }
    ASSERT_EQ(Rows(spec, "verification"), 2u);
    const json& a = (*Layer(spec, "verification"))["data"]["values"][0];
    EXPECT_EQ(a["x"], 2);        // the figure's x is the preview distance
    EXPECT_EQ(a["series"], 20);  // its series the speed
    EXPECT_DOUBLE_EQ(a["y"].get<double>(), 4.0);  // y_scale 1000: mm
    EXPECT_NEAR(a["hi"].get<double>() - a["lo"].get<double>(), 4 * 0.01, 1e-15);
  }
}

TEST(StudyCharts, AnOptimizationDrawsItsConvergenceAndEachOptimumAgainstTheForEachValue) {
  const std::vector<json> charts = ChartsOf("preview_per_speed");
  ASSERT_EQ(charts.size(), 5u);  // convergence, three variables, the objective
  const testing::CsvRows conv = testing::ReadCsv(kResults / "preview_per_speed" / "convergence.csv");
  EXPECT_EQ(Rows(charts[0], "convergence"), FiniteCells(conv, 1));
  EXPECT_EQ(charts[0]["layer"][0]["encoding"]["color"]["title"], "");
  EXPECT_EQ(charts[1]["layer"][0]["encoding"]["x"]["title"], "road speed [m/s]");
  EXPECT_EQ(charts[2]["layer"][0]["encoding"]["y"]["scale"]["type"], "log");
  const std::vector<json> one = ChartsOf("driver_comfort_iso_weighted");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0]["usermeta"]["halfcar"]["kind"], "convergence");
}

TEST(StudyCharts, ColumnsAreNamedByTheirQuantityAndUnit) {
  EXPECT_EQ(ColumnLabel("/rms/front/tyre_deflection"), "rms front tyre deflection [m]");
  EXPECT_EQ(ColumnLabel("/vehicle/front/damping"), "front damping [N s/m]");
  EXPECT_EQ(ColumnLabel("/no/such/thing"), "/no/such/thing");
}

}  // namespace
}  // namespace halfcar
