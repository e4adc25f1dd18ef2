// study.verify: the designs a study reports simulated with the nonlinear model, each metric
// compared with the equivalent-linear value, and the optimum corrected by the Monte Carlo
// bias (study.verify.correct).
#include "study/verification.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "report/documents.h"
#include "report/simulation_report.h"
#include "simulation/design_simulation.h"
#include "solver/design_evaluation.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "spec/json_reader.h"
#include "study/study_runner.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using testing::ReadCsv;

// A short Monte Carlo: 4 realizations of 12 s (2 s transient).
nlohmann::json ShortMonteCarlo(int seed = 3) {
  return {{"realizations", 4}, {"duration", 12}, {"transient", 2}, {"seed", seed}, {"threads", 1}};
}

// An optimize study of the seed vehicle (nearly linear springs: the Monte Carlo confirms it).
nlohmann::json OptimizeStudy() {
  return testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 4, "initial": 1}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.02},
                    {"metric": "/linearization/front/C_eq", "max": 1e6}],
    "optimizer": {"library": "ipopt", "max_evaluations": 60}})"), "verified");
}

RunOptions Quiet(const std::string& dir, int threads = 1) {
  RunOptions options;
  options.out_dir = testing::FreshDir(dir).string();
  options.plots = false;
  options.progress = false;
  options.report = false;
  options.threads = threads;
  return options;
}

size_t Column(const testing::CsvRows& rows, const std::string& name) {
  const auto it = std::find(rows[0].begin(), rows[0].end(), name);
  EXPECT_NE(it, rows[0].end()) << name;
  return static_cast<size_t>(it - rows[0].begin());
}

TEST(Verify, TheOptimumIsSimulatedAndAgreesWithTheLinearValuesOfAnIndependentSimulation) {
  nlohmann::json doc = OptimizeStudy();
  doc["study"]["verify"] = {{"monte_carlo", ShortMonteCarlo()}};
  const RunOptions options = Quiet("verify_optimum");
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  const nlohmann::json& v = r.summary["verification"];
  ASSERT_EQ(v["designs_verified"], 1) << v.dump(2);
  EXPECT_EQ(v["computed"], 1);
  // The equivalent damping is not a response output: only the two rms metrics are compared.
  EXPECT_EQ(v["metrics"], nlohmann::json({"/rms/body/heave_acceleration", "/rms/front/suspension_stroke"}));
  const auto rows = ReadCsv(fs::path(options.out_dir) / "verification.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], "optimum");
  // The same design simulated directly (SimulateDesign, the simulate command's route) with the
  // same settings gives the same numbers, and its equivalent-linear value is the study's.
  const double preview = std::stod(rows[1][Column(rows, "/control/preview_distance")]);
  EXPECT_EQ(preview, r.summary["result"]["best"]["values"]["/control/preview_distance"].get<double>());
  nlohmann::json design = testing::SeedSpec();
  design["control"]["preview_distance"] = preview;
  const DesignSpec spec = ParseDesignSpec(design, "");
  const nlohmann::json settings = ShortMonteCarlo();
  ObjectReader block(settings, "/monte_carlo");
  const MonteCarloOptions mc = ReadMonteCarloOptions(block);
  const DesignSimulation s = SimulateDesign(spec.design, spec.linearization, mc);
  const nlohmann::json direct = SimulationToJson(spec.design, mc, s, design);
  for (const std::string metric : {"/rms/body/heave_acceleration", "/rms/front/suspension_stroke"}) {
    SCOPED_TRACE(metric);
    const double el = std::stod(rows[1][Column(rows, metric + " equivalent_linear")]);
    const double mcv = std::stod(rows[1][Column(rows, metric + " monte_carlo")]);
    const double se = std::stod(rows[1][Column(rows, metric + " monte_carlo_stderr")]);
    EXPECT_EQ(el, r.summary["result"]["best"]["metrics"][metric].get<double>());
    EXPECT_EQ(el, *ReadMetric(direct["equivalent_linear"], metric));
    EXPECT_EQ(mcv, *ReadMetric(direct, metric));
    EXPECT_EQ(se, *ReadMetric(direct, metric.substr(0, 4) + "_stderr" + metric.substr(4)));
    EXPECT_EQ(std::stod(rows[1][Column(rows, metric + " band_limited_linear")]),
              *ReadMetric(direct["band_limited_linear"], metric));
    const double band = std::stod(rows[1][Column(rows, metric + " band_limited_linear")]);
    EXPECT_NEAR(std::stod(rows[1][Column(rows, metric + " deviation")]), mcv / band - 1, 1e-15);
    EXPECT_NEAR(std::stod(rows[1][Column(rows, metric + " nonlinear_estimate")]), el + (mcv - band), 1e-15 * el);
    // Nearly linear springs: within 2 standard errors or 2 %.
    EXPECT_EQ(rows[1][Column(rows, metric + " agrees")], "true")
        << "el " << el << " mc " << mcv << " se " << se;
  }
  EXPECT_EQ(rows[1][Column(rows, "agrees")], "true");
  EXPECT_EQ(v["agreed"], 1);
  for (const auto& w : r.warnings) EXPECT_EQ(w.find("verification"), std::string::npos) << w;
  // Units beside it, as for evaluations.csv.
  const auto units = ReadCsv(fs::path(options.out_dir) / "verification_units.csv");
  ASSERT_EQ(units.size(), rows[0].size() + 1);
  for (const auto& u : units) {
    if (u[0] == "/rms/front/suspension_stroke monte_carlo_stderr") {
      EXPECT_EQ(u[1], "m");
    }
    if (u[0] == "/rms/body/heave_acceleration deviation") {
      EXPECT_EQ(u[1], "-");
    }
    if (u[0] == "/control/preview_distance") {
      EXPECT_EQ(u[1], "m");
    }
  }
  // A rerun simulates nothing again.
  const RunResult again = RunStudy(ParseStudySpec(doc, ""), options);
  EXPECT_EQ(again.summary["verification"]["computed"], 0);
  EXPECT_EQ(again.summary["verification"]["from_store"], 1);
  const auto rows_again = ReadCsv(fs::path(options.out_dir) / "verification.csv");
  const size_t source = Column(rows, "source"), wall = Column(rows, "wall_time");
  EXPECT_EQ(rows_again[1][source], "store");
  for (size_t c = 0; c < rows[1].size(); ++c) {
    if (c != source && c != wall) {
      EXPECT_EQ(rows_again[1][c], rows[1][c]) << rows[0][c];
    }
  }
}

TEST(Verify, ADesignThatDisagreesIsWarnedAboutOneLineEach) {
  // A tolerance no simulation meets (a millionth of a standard error or of the value): the
  // warning's logic, whatever the physics.
  nlohmann::json doc = OptimizeStudy();
  doc["study"]["verify"] = {{"monte_carlo", ShortMonteCarlo()},
                            {"tolerance", {{"standard_errors", 1e-6}, {"relative", 1e-9}}}};
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), Quiet("verify_disagree"));
  int lines = 0;
  for (const auto& w : r.warnings) {
    if (w.rfind("verification: optimum: ", 0) != 0) continue;
    ++lines;
    EXPECT_NE(w.find("/rms/body/heave_acceleration simulated "), std::string::npos) << w;
    EXPECT_NE(w.find("2 of 2 metrics"), std::string::npos) << w;
  }
  EXPECT_EQ(lines, 1);
  EXPECT_EQ(r.summary["verification"]["disagreed"], 1);
  EXPECT_EQ(r.summary["verification"]["disagreeing"], nlohmann::json({"optimum"}));
  EXPECT_EQ(r.summary["warnings"], nlohmann::json(r.warnings));
}

TEST(Verify, RowsAreTheSameOnAnyThreadCount) {
  nlohmann::json doc = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "pareto",
    "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e4, "initial": 10, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
    "optimizer": {"library": "ipopt", "relative_tolerance": 1e-5, "max_evaluations": 200},
    "pareto": {"method": "epsilon_constraint", "points": 4}})"), "front");
  nlohmann::json mc = ShortMonteCarlo();
  mc.erase("threads");
  doc["study"]["verify"] = {{"monte_carlo", mc}};
  const RunOptions one = Quiet("verify_threads_1", 1), two = Quiet("verify_threads_2", 2);
  const RunResult a = RunStudy(ParseStudySpec(doc, ""), one);
  const RunResult b = RunStudy(ParseStudySpec(doc, ""), two);
  const auto ra = ReadCsv(fs::path(one.out_dir) / "verification.csv");
  const auto rb = ReadCsv(fs::path(two.out_dir) / "verification.csv");
  // Every front point, the knee among them.
  ASSERT_EQ(ra.size(), a.summary["pareto"]["front_size"].get<size_t>() + 1);
  int knees = 0;
  for (size_t i = 1; i < ra.size(); ++i) knees += ra[i][0] == "knee";
  EXPECT_EQ(knees, 1);
  ASSERT_EQ(ra.size(), rb.size());
  const size_t wall = Column(ra, "wall_time");
  for (size_t i = 0; i < ra.size(); ++i) {
    for (size_t c = 0; c < ra[i].size(); ++c) {
      if (c != wall) {
        EXPECT_EQ(ra[i][c], rb[i][c]) << "row " << i << " " << ra[0][c];
      }
    }
  }
}

// The corrected optimum of a study whose constraint binds (a tyre deflection below the
// unconstrained optimum's 3.47 mm): each corrected optimization moves the constraint by the
// bias of the iterate before, and with the same seeds at every iterate the bias changes
// little between neighbouring designs, so the loop settles and the corrected design meets the
// constraint on the nonlinear estimate.
TEST(Verify, CorrectionSettlesAndMeetsTheConstraintInSimulation) {
  nlohmann::json doc = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e4, "initial": 10, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/tyre_deflection", "max": 0.003}],
    "optimizer": {"library": "ipopt", "relative_tolerance": 1e-9, "max_evaluations": 200}})"), "corrected");
  doc["study"]["verify"] = {{"monte_carlo", ShortMonteCarlo(11)}, {"correct", true}, {"max_iterations", 6}};
  const RunOptions options = Quiet("verify_correct");
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  const nlohmann::json& c = r.summary["correction"]["runs"][0];
  ASSERT_TRUE(c["settled"].get<bool>()) << c.dump(2);
  const int chosen = c["chosen_iteration"];
  EXPECT_GE(chosen, 1);
  const std::string td = "/rms/front/tyre_deflection";
  const nlohmann::json& it = c["iterations"][static_cast<size_t>(chosen)];
  const nlohmann::json& before = c["iterations"][static_cast<size_t>(chosen - 1)];
  const double estimate = it["nonlinear_estimate"][td], error = it["monte_carlo_stderr"][td];
  // The linear optimum sits on the constraint; the corrected one sits on it in the nonlinear
  // estimate, within the change of the bias between the last two iterates.
  EXPECT_NEAR(c["iterations"][0]["equivalent_linear"][td].get<double>(), 0.003, 1e-8);
  EXPECT_NEAR(estimate, 0.003, 2 * error);
  for (const nlohmann::json* i : {&it, &before}) {
    const double el = (*i)["equivalent_linear"][td], band = (*i)["band_limited_linear"][td];
    const double mc = (*i)["monte_carlo"][td];
    EXPECT_NEAR((*i)["nonlinear_estimate"][td].get<double>(), el + (mc - band), 1e-15);
  }
  // The bias it was optimized with is the nonlinear estimate minus the linear value of the
  // iterate before, so that its own linear value plus that bias meets the constraint.
  const double bias = it["bias"][td];
  EXPECT_DOUBLE_EQ(bias, before["nonlinear_estimate"][td].get<double>() - before["equivalent_linear"][td].get<double>());
  EXPECT_NEAR(it["equivalent_linear"][td].get<double>() + bias, 0.003, 1e-8);
  // best_design.json is the corrected optimum, linear_optimum.json the linear one.
  const nlohmann::json best = ReadJsonFile((fs::path(options.out_dir) / "best_design.json").string());
  const nlohmann::json linear = ReadJsonFile((fs::path(options.out_dir) / "linear_optimum.json").string());
  EXPECT_EQ(best["control"]["weights"]["front"]["tyre_deflection"],
            c["optimum"]["values"]["/control/weights/front/tyre_deflection"]);
  EXPECT_EQ(linear["control"]["weights"]["front"]["tyre_deflection"],
            r.summary["result"]["best"]["values"]["/control/weights/front/tyre_deflection"]);
  EXPECT_TRUE(best["corrected"]["settled"].get<bool>());
  // Both are specs evaluate accepts as they are, and give the linear values of the summary.
  const nlohmann::json evaluated = EvaluateDocument(best, "", {}, "");
  EXPECT_EQ(*ReadMetric(evaluated, td), it["equivalent_linear"][td].get<double>());
  EXPECT_NO_THROW(EvaluateDocument(linear, "", {}, ""));
  // Both designs are verified; the corrected one agrees with its corrected prediction.
  const auto rows = ReadCsv(fs::path(options.out_dir) / "verification.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][0], "optimum");
  EXPECT_EQ(rows[2][0], "linear optimum");
  EXPECT_EQ(rows[1][Column(rows, "agrees")], "true");
  // Every simulation was one of the correction's (common seeds, the store): none repeated.
  EXPECT_EQ(r.summary["verification"]["computed"], 0);
  const auto table = ReadCsv(fs::path(options.out_dir) / "correction.csv");
  EXPECT_EQ(table.size(), c["iterations"].size() + 1);
}

// A sweep reports its best point: it is verified, and a figure of a compared metric draws it.
TEST(Verify, ASweepVerifiesItsBestPointAndItsFigureDrawsIt) {
  nlohmann::json doc = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/control/preview_distance", "values": [0, 1, 2]},
                  {"path": "/road/speed", "values": [10, 20]}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.02}],
    "figures": [{"name": "stroke", "x": "/control/preview_distance", "series": "/road/speed",
                 "y": "/rms/front/suspension_stroke", "y_scale": 1000}]})"), "swept");
  doc["study"]["verify"] = {{"monte_carlo", ShortMonteCarlo()}};
  RunOptions options = Quiet("verify_sweep");
  options.plots = true;
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  const auto rows = ReadCsv(fs::path(options.out_dir) / "verification.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], "best");
  EXPECT_EQ(std::stod(rows[1][Column(rows, "/control/preview_distance")]),
            r.summary["best"]["values"]["/control/preview_distance"].get<double>());
  EXPECT_EQ(std::stod(rows[1][Column(rows, "/road/speed")]), r.summary["best"]["values"]["/road/speed"].get<double>());
  // The figure's script draws the best point's nonlinear estimate, in mm, with bars of 2 standard
  // errors.
  std::ifstream gp(fs::path(options.out_dir) / "stroke.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  const std::string x = std::to_string(Column(rows, "/control/preview_distance") + 1);
  const std::string y = std::to_string(Column(rows, "/rms/front/suspension_stroke nonlinear_estimate") + 1);
  const std::string e = std::to_string(Column(rows, "/rms/front/suspension_stroke monte_carlo_stderr") + 1);
  EXPECT_NE(script.find("'verification.csv' skip 1 using " + x + ":(1000*column(" + y + ")):(2000*column(" + e + ")) with yerrorbars"),
            std::string::npos)
      << script;
}

// for_each: each run's optimum corrected and both of its designs verified.
TEST(Verify, EachForEachRunIsCorrectedAndVerified) {
  nlohmann::json doc = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "optimize",
    "for_each": {"path": "/road/speed", "values": [15, 25]},
    "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e4, "initial": 10, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/tyre_deflection", "max": 0.003}],
    "optimizer": {"library": "ipopt", "max_evaluations": 200}})"), "each");
  doc["study"]["verify"] = {{"monte_carlo", ShortMonteCarlo()}, {"correct", true}};
  const RunOptions options = Quiet("verify_for_each");
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  const nlohmann::json& runs = r.summary["correction"]["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["run"], "/road/speed = 15");
  EXPECT_EQ(runs[1]["run"], "/road/speed = 25");
  // Each run's designs are that run's speed.
  EXPECT_EQ(runs[1]["optimum"]["design"]["road"]["speed"], 25);
  const auto rows = ReadCsv(fs::path(options.out_dir) / "verification.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[1][0], "/road/speed = 15");
  EXPECT_EQ(rows[2][0], "/road/speed = 15 linear");
  EXPECT_EQ(rows[3][0], "/road/speed = 25");
  EXPECT_EQ(rows[4][1], "25");
  // The linear optima are the runs' own.
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(std::stod(rows[2 + 2 * i][Column(rows, "/control/weights/front/tyre_deflection")]),
              r.summary["runs"][i]["best"]["values"]["/control/weights/front/tyre_deflection"].get<double>());
  }
  const auto table = ReadCsv(fs::path(options.out_dir) / "correction.csv");
  EXPECT_EQ(table.size(), runs[0]["iterations"].size() + runs[1]["iterations"].size() + 1);
  EXPECT_EQ(table[0][1], "/road/speed");
}

// A Pareto study's points corrected one by one: each point's first objective minimized at its
// own linear level of the second, on the linearization plus the bias. The springs of
// studies/strong_hysteresis_verified.json: the linearization underestimates the strokes, so
// every corrected point holds its level of front stroke on the nonlinear estimate, with a
// smaller linear stroke than the point it started from.
TEST(Verify, EachParetoPointIsCorrectedAtItsOwnLevel) {
  nlohmann::json doc = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "pareto",
    "variables": [{"path": "/vehicle/front/damping", "lower": 300, "upper": 8000, "initial": 1290, "scale": "log"},
                  {"path": "/vehicle/rear/damping", "lower": 300, "upper": 8000, "initial": 1620, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/suspension_stroke"}],
    "optimizer": {"library": "ipopt", "relative_tolerance": 1e-8, "max_evaluations": 300},
    "pareto": {"method": "epsilon_constraint", "points": 3}})"), "front");
  for (const char* axle : {"front", "rear"}) {
    doc["vehicle"][axle]["alpha"] = 0.1;
    doc["vehicle"][axle]["bouc_wen"] = {{"A", 1.5}, {"beta", 1875}, {"gamma", 1875}, {"n", 2}};
  }
  doc["control"] = {{"law", "passive"}};
  doc["study"]["verify"] = {{"monte_carlo", {{"realizations", 8}, {"duration", 40}, {"seed", 5}}},
                            {"correct", true}, {"max_iterations", 8}};
  const RunOptions options = Quiet("verify_pareto_correct", 2);
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  const nlohmann::json& runs = r.summary["correction"]["runs"];
  ASSERT_EQ(runs.size(), r.summary["pareto"]["front_size"].get<size_t>());
  const std::string stroke = "/rms/front/suspension_stroke";
  int knees = 0;
  for (const nlohmann::json& run : runs) {
    SCOPED_TRACE(run["run"].get<std::string>());
    knees += run["run"] == "knee";
    const nlohmann::json& first = run["iterations"][0];
    const nlohmann::json& chosen = run["iterations"][run["chosen_iteration"].get<size_t>()];
    const double level = first["equivalent_linear"][stroke];
    if (!run["settled"].get<bool>()) continue;  // said in a warning; the rest holds for the settled
    if (!chosen["feasible_simulated"].get<bool>()) {
      // A point on the variables' bounds cannot move to hold its level: it says so.
      EXPECT_NE(run["message"].get<std::string>().find("does not meet the constraints"), std::string::npos);
      const nlohmann::json& v = chosen["values"];
      const double front = v["/vehicle/front/damping"];
      EXPECT_TRUE(std::abs(front - 8000) < 1e-6 * 8000 || std::abs(front - 300) < 1e-6 * 300) << v;
      continue;
    }
    EXPECT_NEAR(chosen["nonlinear_estimate"][stroke].get<double>(), level,
                3 * chosen["monte_carlo_stderr"][stroke].get<double>() + 1e-6 * level);
    EXPECT_LT(chosen["equivalent_linear"][stroke].get<double>(), level);
  }
  EXPECT_EQ(knees, 1);
  // The corrected knee is best_design.json, the linear knee linear_optimum.json.
  const nlohmann::json best = ReadJsonFile((fs::path(options.out_dir) / "best_design.json").string());
  EXPECT_TRUE(best.contains("corrected"));
  EXPECT_EQ(ReadJsonFile((fs::path(options.out_dir) / "linear_optimum.json").string())["vehicle"]["front"]["damping"],
            r.summary["pareto"]["knee"]["values"]["/vehicle/front/damping"]);
  const auto rows = ReadCsv(fs::path(options.out_dir) / "verification.csv");
  EXPECT_EQ(rows.size(), 2 * runs.size() + 1);
}

// A simulation that diverges (springs whose yield displacement is 10 µm: the Bouc–Wen law is
// then stiffer than RK4 at 1 ms) is a failed row with its reason and a warning, not the
// study's end; it is stored, so a rerun does not simulate it again.
TEST(Verify, ADivergedSimulationIsAFailedRowKeptInTheStore) {
  nlohmann::json doc = OptimizeStudy();
  for (const char* axle : {"front", "rear"}) {
    doc["vehicle"][axle]["bouc_wen"] = {{"A", 1.5}, {"beta", 150000}, {"gamma", 150000}, {"n", 1}};
  }
  doc["study"]["verify"] = {{"monte_carlo", {{"realizations", 2}, {"duration", 5}, {"transient", 1}}}};
  const RunOptions options = Quiet("verify_diverged");
  for (int run = 0; run < 2; ++run) {
    SCOPED_TRACE(run);
    const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
    const nlohmann::json& v = r.summary["verification"];
    EXPECT_EQ(v["failed"], 1);
    EXPECT_EQ(v["agreed"], 0);
    EXPECT_EQ(v["computed"], run == 0 ? 1 : 0);
    EXPECT_EQ(v["from_store"], run == 0 ? 0 : 1);
    const auto rows = ReadCsv(fs::path(options.out_dir) / "verification.csv");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1][Column(rows, "status")], "failed");
    EXPECT_NE(rows[1][Column(rows, "reason")].find("diverged"), std::string::npos) << rows[1][Column(rows, "reason")];
    EXPECT_EQ(rows[1][Column(rows, "agrees")], "");
    int lines = 0;
    for (const auto& w : r.warnings) lines += w.rfind("verification: optimum: the Monte Carlo simulation failed: ", 0) == 0;
    EXPECT_EQ(lines, 1);
  }
}

TEST(Verify, SettingsAreValidatedWithTheirPaths) {
  const auto error = [](nlohmann::json doc) {
    try {
      ParseStudySpec(doc, "");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto with = [](const nlohmann::json& verify) {
    nlohmann::json doc = OptimizeStudy();
    doc["study"]["verify"] = verify;
    return doc;
  };
  EXPECT_EQ(error(with({{"monte_carlo", {{"realizations", 1}}}})).rfind("/study/verify/monte_carlo/realizations: 1", 0), 0u)
      << error(with({{"monte_carlo", {{"realizations", 1}}}}));
  EXPECT_EQ(error(with({{"tolerance", {{"relative", 2}}}})).rfind("/study/verify/tolerance/relative: 2", 0), 0u);
  EXPECT_EQ(error(with({{"tolerance", {{"standard_errors", 0}}}})).rfind("/study/verify/tolerance/standard_errors: 0", 0), 0u);
  EXPECT_EQ(error(with({{"max_iterations", 0}})).rfind("/study/verify/max_iterations: 0", 0), 0u);
  EXPECT_EQ(error(with({{"corect", true}})).rfind("/study/verify/corect", 0), 0u);
  EXPECT_NE(error(with({{"corect", true}})).find("correct"), std::string::npos);
  EXPECT_EQ(error(with({{"correct", "yes"}})).rfind("/study/verify/correct", 0), 0u);
  // Nothing simulate gives among the metrics.
  nlohmann::json iterations = OptimizeStudy();
  iterations["study"]["objectives"] = {{{"metric", "/linearization/iterations"}}};
  iterations["study"].erase("constraints");
  iterations["study"]["verify"] = nlohmann::json::object();
  EXPECT_EQ(error(iterations).rfind("/study/verify: no objective or constraint metric", 0), 0u) << error(iterations);
  // The correction re-optimizes: optimize and Pareto studies only.
  nlohmann::json swept = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/control/preview_distance", "values": [0, 1]}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "verify": {"correct": true}})"));
  EXPECT_EQ(error(swept).rfind("/study/verify/correct: true is not allowed", 0), 0u) << error(swept);
  // A sweep reports a design only with an objective.
  nlohmann::json sweep = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/control/preview_distance", "values": [0, 1]}],
    "constraints": [{"metric": "/rms/front/tyre_deflection", "max": 1}],
    "verify": {}})"));
  EXPECT_EQ(error(sweep).rfind("/study/verify: a sweep without objectives", 0), 0u) << error(sweep);
  EXPECT_EQ(error(with(nlohmann::json::object())), "accepted");
}

TEST(Verify, AgreementIsWithinTheStandardErrorsOrTheRelativeTolerance) {
  StudyVerify v;  // 2 standard errors or 2 %
  EXPECT_TRUE(MetricAgrees(v, 1.0, 1.019, 0.0));
  EXPECT_FALSE(MetricAgrees(v, 1.0, 1.021, 0.0));
  EXPECT_TRUE(MetricAgrees(v, 1.0, 1.049, 0.025));
  EXPECT_FALSE(MetricAgrees(v, 1.0, 1.051, 0.025));
  EXPECT_TRUE(MetricAgrees(v, -1.0, -0.981, 0.0));
  EXPECT_FALSE(MetricAgrees(v, 0.0, 1e-9, 0.0));
}

}  // namespace
}  // namespace halfcar
