// The figures a study and a fit draw, end to end, read from the gnuplot scripts they keep:
// legends in quantity-and-unit words, below the axes; a colour-blind-safe palette without
// yellow; a Pareto figure whose axes span the feasible evaluations unless asked otherwise; the
// fit's loops with their RMSE and R².
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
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

void ExpectPaletteAndKey(const std::string& script) {
  EXPECT_NE(script.find("set linetype 1 lc rgb '#0072B2'"), std::string::npos) << script;
  EXPECT_NE(script.find("set linetype 2 lc rgb '#D55E00'"), std::string::npos);
  // No yellow: neither Okabe-Ito's nor gnuplot's default fifth colour.
  for (const char* yellow : {"#F0E442", "#e6ab02", "#ffff00", "#f0e442"}) {
    EXPECT_EQ(script.find(yellow), std::string::npos) << yellow;
  }
  EXPECT_NE(script.find("set key outside below center horizontal"), std::string::npos);
}

TEST(Plots, SweepLegendsAreWordsWithUnitsBelowTheAxes) {
  const fs::path dir = testing::FreshDir("plots_sweep");
  const json study = testing::StudyWith(json::parse(R"({"kind": "sweep",
      "variables": [{"path": "/road/speed", "values": [10, 20]},
                    {"path": "/vehicle/rear/damping", "values": [1000, 2000]}],
      "figures": [{"name": "stroke", "x": "/road/speed", "series": "/vehicle/rear/damping",
                   "y": "/rms/rear/suspension_stroke", "y_scale": 1000}]})"), "legends");
  const auto r = RunHalfcar("run " + testing::WriteJsonFile(dir, "study.json", study).string() + " -o " + (dir / "out").string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string script = testing::ReadWholeFile((dir / "out" / "stroke.gp").string());
  ExpectPaletteAndKey(script);
  EXPECT_NE(script.find("title 'rear damping = 1000 N s/m'"), std::string::npos) << script;
  EXPECT_NE(script.find("title 'rear damping = 2000 N s/m'"), std::string::npos);
  EXPECT_EQ(script.find("title '/vehicle/rear/damping"), std::string::npos);
  EXPECT_NE(script.find("set xlabel 'road speed [m/s]'"), std::string::npos);
  EXPECT_NE(script.find("set ylabel 'rms rear suspension stroke [mm]'"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "stroke.png"));
}

// A Pareto study with a constraint that some evaluations break: the axes span the feasible
// ones (computed here from evaluations.csv's `feasible` column), with a 5 % margin; asked for
// "all", gnuplot's own autoscale over every point.
TEST(Plots, TheParetoFigureSpansTheFeasibleEvaluations) {
  const fs::path dir = testing::FreshDir("plots_pareto");
  json block = json::parse(R"({
    "kind": "pareto",
    "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 100000, "scale": "log"},
                  {"path": "/control/preview_distance", "lower": 0, "upper": 3}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
    "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.008}],
    "pareto": {"method": "nsga2", "points": 16, "generations": 6, "seed": 2}})");
  for (const bool all : {false, true}) {
    if (all) block["pareto"]["plot_range"] = "all";
    const std::string name = all ? "all" : "feasible";
    const auto r = RunHalfcar("run " + testing::WriteJsonFile(dir, name + ".json", testing::StudyWith(block, name)).string() +
                              " -o " + (dir / name).string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string script = testing::ReadWholeFile((dir / name / "pareto.gp").string());
    ExpectPaletteAndKey(script);
    EXPECT_NE(script.find("title 'infeasible evaluations'"), std::string::npos) << script;
    EXPECT_NE(script.find("title 'feasible evaluations'"), std::string::npos);
    const testing::CsvRows rows = testing::ReadCsv(dir / name / "evaluations.csv");
    const size_t f = Column(rows, "feasible"), x = Column(rows, "/rms/body/heave_acceleration");
    double lo = 1e300, hi = -1e300, all_hi = -1e300;
    size_t infeasible = 0;
    for (size_t i = 1; i < rows.size(); ++i) {
      const double v = std::stod(rows[i][x]);
      all_hi = std::max(all_hi, v);
      if (rows[i][f] != "true") {
        ++infeasible;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    ASSERT_GT(infeasible, 0u) << "no infeasible evaluation: the figure's range would prove nothing";
    const std::smatch match = [&] {
      std::smatch m;
      std::regex_search(script, m, std::regex("set xrange \\[([^:]+):([^\\]]+)\\]"));
      return m;
    }();
    if (all) {
      EXPECT_TRUE(match.empty()) << script;
    } else {
      ASSERT_FALSE(match.empty()) << script;
      EXPECT_NEAR(std::stod(match[1]), lo - 0.05 * (hi - lo), 1e-12 * hi);
      EXPECT_NEAR(std::stod(match[2]), hi + 0.05 * (hi - lo), 1e-12 * hi);
    }
  }
}

// The loop figures carry the fit quality of their loop, as fit.json reports it.
TEST(Plots, FitLoopsShowTheirRmseAndR2) {
  const fs::path dir = testing::FreshDir("plots_fit");
  const auto r = RunHalfcar("fit " + testing::StudiesDir() + "/fit_example.json -o " + (dir / "fit.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json fit = ReadJsonFile((dir / "fit.json").string());
  for (size_t l = 0; l < fit["loops"].size(); ++l) {
    const std::string svg = testing::ReadWholeFile((dir / ("fit_loop" + std::to_string(l + 1) + ".svg")).string());
    char quality[96];
    std::snprintf(quality, sizeof quality, "(RMSE %.4g N, R² %.4f)", fit["loops"][l]["rmse"].get<double>(),
                  fit["loops"][l]["r2"].get<double>());
    EXPECT_NE(svg.find(quality), std::string::npos) << quality;
  }
}

}  // namespace
}  // namespace halfcar
