#include "study/study_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "simulation/rms_statistics.h"
#include "spec/design_spec.h"
#include "spec/json_reader.h"
#include "study/sweep_study.h"
#include "support/skip.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

using testing::ReadCsv;

// Linear springs, passive, I = M a b: the front stroke has a closed form (docs/method.md §6).
nlohmann::json QuarterCarSweep() {
  nlohmann::json doc = testing::SeedSpec();
  for (const char* axle : {"front", "rear"}) doc["vehicle"][axle]["alpha"] = 1.0;
  doc["vehicle"]["pitch_inertia"] = 730 * 1.011 * 1.803;
  doc["control"] = {{"law", "passive"}};
  doc["name"] = "quarter";
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/vehicle/front/damping", "values": [800, 1290, 2500]},
                  {"path": "/road/speed", "values": [10, 20]}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.012}],
    "figures": [{"name": "stroke", "x": "/vehicle/front/damping", "series": "/road/speed",
                 "y": "/rms/front/suspension_stroke", "y_scale": 1000}]})");
  return doc;
}

double StrokeRms(double damping, double speed) {
  const double ms = 730 * 1.803 / (1.011 + 1.803), mu = 40;
  const double q = 2 * std::numbers::pi * 1e-5 * speed;
  return std::sqrt(q * (ms + mu) / (2 * damping));
}

TEST(RunStudy, SweepFigureHoldsTheClosedFormAndRerunComputesNothing) {
  const auto dir = testing::FreshDir("runner_sweep");
  const StudySpec spec = ParseStudySpec(QuarterCarSweep(), "");
  RunOptions options;
  options.out_dir = dir.string();
  options.plots = false;
  options.progress = false;
  const RunResult first = RunStudy(spec, options);
  EXPECT_EQ(first.evaluations, 6);
  EXPECT_EQ(first.computed, 6);
  EXPECT_EQ(first.from_store, 0);
  EXPECT_EQ(first.failed, 0);

  const auto fig = ReadCsv(dir / "stroke.csv");
  ASSERT_EQ(fig.size(), 4u);  // header + 3 dampings
  ASSERT_EQ(fig[0].size(), 3u);
  EXPECT_EQ(fig[0][0], "/vehicle/front/damping");
  const double dampings[] = {800, 1290, 2500}, speeds[] = {10, 20};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(std::stod(fig[i + 1][0]), dampings[i]);
    for (int j = 0; j < 2; ++j) {
      const double expected = 1000 * StrokeRms(dampings[i], speeds[j]);
      EXPECT_NEAR(std::stod(fig[i + 1][j + 1]), expected, 1e-8 * expected);
    }
  }
  const auto rows = ReadCsv(dir / "evaluations.csv");
  EXPECT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0][1], "/vehicle/front/damping");
  EXPECT_EQ(rows[0][2], "/road/speed");

  // Best feasible design: the constraint (stroke <= 12 mm) excludes low damping at 20 m/s;
  // the best heave acceleration among the rest, found independently here.
  const nlohmann::json summary = ReadJsonFile((dir / "summary.json").string());
  ASSERT_TRUE(summary.contains("best"));
  EXPECT_EQ(summary["study"], QuarterCarSweep());
  EXPECT_TRUE(summary.contains("version"));
  const nlohmann::json best_design = summary["best"]["design"];
  EXPECT_NO_THROW(ParseDesignSpec(best_design, "", {"name"}));
  double best = 1e300;
  const auto header = rows[0];
  const size_t heave = std::find(header.begin(), header.end(), "/rms/body/heave_acceleration") - header.begin();
  const size_t stroke = std::find(header.begin(), header.end(), "/rms/front/suspension_stroke") - header.begin();
  ASSERT_LT(heave, header.size());
  for (size_t r = 1; r < rows.size(); ++r) {
    if (std::stod(rows[r][stroke]) <= 0.012) best = std::min(best, std::stod(rows[r][heave]));
  }
  EXPECT_EQ(summary["best"]["metrics"]["/rms/body/heave_acceleration"].get<double>(), best);

  const RunResult second = RunStudy(spec, options);
  EXPECT_EQ(second.computed, 0);
  EXPECT_EQ(second.from_store, 6);
  EXPECT_EQ(ReadCsv(dir / "stroke.csv"), fig);
}

// A sweep longer than one batch (kSweepChunk points) is evaluated in batches, and its rows are
// handed on batch by batch: every row in sweep order, each against the closed form, a design
// met again in a later batch is a repeat of the first, as in one batch of all; the figure
// holds every batch's points and the best point is the best row of evaluations.csv.
// Figures are drawn side by side at the end: each PNG is the one its own script draws (what
// gnuplot makes of the kept .gp file), nothing partial stays behind, and without gnuplot each
// figure's warning comes in figure order while the study itself stands.
TEST(RunStudy, FiguresDrawnSideBySideAreEachTheirOwnAndWarnInOrder) {
  nlohmann::json doc = QuarterCarSweep();
  nlohmann::json& figures = doc["study"]["figures"];
  for (const char* name : {"heave", "tyre", "rear_stroke"}) {
    nlohmann::json f = figures[0];
    f["name"] = name;
    figures.push_back(f);
  }
  figures[1]["y"] = "/rms/body/heave_acceleration";
  figures[2]["y"] = "/rms/front/tyre_deflection";
  figures[3]["y"] = "/rms/rear/suspension_stroke";
  const StudySpec spec = ParseStudySpec(doc, "");
  RunOptions options;
  options.progress = false;
  options.threads = 4;
  const std::vector<std::string> names = {"stroke", "heave", "tyre", "rear_stroke"};
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    const auto dir = testing::FreshDir("runner_figures");
    options.out_dir = dir.string();
    const RunResult r = RunStudy(spec, options);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    const auto again = testing::FreshDir("runner_figures_one_by_one");
    for (const std::string& name : names) {
      ASSERT_TRUE(std::filesystem::exists(dir / (name + ".png"))) << name;
      EXPECT_FALSE(std::filesystem::exists(dir / (name + ".partial.png"))) << name;
      EXPECT_FALSE(std::filesystem::exists(dir / (name + ".partial.gp"))) << name;
      // The same script run alone, from the same CSV files, draws the same bytes.
      for (const std::string& file : {name + ".gp", name + ".csv"}) {
        std::filesystem::copy_file(dir / file, again / file);
      }
      ASSERT_EQ(std::system(("cd '" + again.string() + "' && gnuplot " + name + ".gp").c_str()), 0);
      std::ifstream a(dir / (name + ".png"), std::ios::binary), b(again / (name + ".png"), std::ios::binary);
      const std::string bytes_a((std::istreambuf_iterator<char>(a)), {});
      const std::string bytes_b((std::istreambuf_iterator<char>(b)), {});
      EXPECT_FALSE(bytes_a.empty()) << name;
      EXPECT_TRUE(bytes_a == bytes_b) << name;
    }
  }
  const auto dir = testing::FreshDir("runner_figures_no_gnuplot");
  options.out_dir = dir.string();
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  setenv("PATH", "/nonexistent", 1);
  const RunResult r = RunStudy(spec, options);
  setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(r.evaluations, 6);
  ASSERT_EQ(r.warnings.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_NE(r.warnings[i].find("gnuplot not found"), std::string::npos) << r.warnings[i];
    EXPECT_NE(r.warnings[i].find(names[i] + ".png"), std::string::npos) << r.warnings[i];
    EXPECT_TRUE(std::filesystem::exists(dir / (names[i] + ".csv"))) << names[i];
  }
}

// With plot_format kSvg every figure is <name>.svg (a whole SVG document with the axis
// labels), its kept script draws SVG, the PNG of an earlier run into the same directory is
// gone, and summary.json names the SVG.
TEST(RunStudy, FiguresInSvgWhenAsked) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) HALFCAR_SKIP_TEST("gnuplot not installed");
  const StudySpec spec = ParseStudySpec(QuarterCarSweep(), "");
  const auto dir = testing::FreshDir("runner_figures_svg");
  RunOptions options;
  options.progress = false;
  options.out_dir = dir.string();
  const std::string name = spec.figures.at(0).name;
  ASSERT_TRUE(RunStudy(spec, options).warnings.empty());
  ASSERT_TRUE(std::filesystem::exists(dir / (name + ".png")));
  options.plot_format = FigureFormat::kSvg;
  const RunResult r = RunStudy(spec, options);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  std::ifstream in(dir / (name + ".svg"));
  const std::string svg((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  std::ifstream gp(dir / (name + ".gp"));
  const std::string script((std::istreambuf_iterator<char>(gp)), {});
  // The axis labels of the script, with their units, are in the figure.
  for (const std::string axis : {"xlabel", "ylabel"}) {
    const size_t at = script.find("set " + axis + " '");
    ASSERT_NE(at, std::string::npos) << axis;
    const size_t begin = at + axis.size() + 6, end = script.find('\'', begin);
    const std::string label = script.substr(begin, end - begin);
    EXPECT_NE(label.find('['), std::string::npos) << label;  // a unit
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  EXPECT_NE(script.find("set terminal svg"), std::string::npos) << script;
  EXPECT_NE(script.find("set output '" + name + ".svg'"), std::string::npos) << script;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_NE(entry.path().extension(), ".png") << entry.path();
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
  EXPECT_EQ(r.summary["figures"][0]["svg"], name + ".svg");
  EXPECT_FALSE(r.summary["figures"][0].contains("png"));
}

TEST(RunStudy, ASweepOfManyBatchesKeepsTheOrderAndTheRepeats) {
  const auto dir = testing::FreshDir("runner_sweep_batches");
  nlohmann::json doc = QuarterCarSweep();
  std::vector<double> dampings;
  for (int i = 0; i < 350; ++i) dampings.push_back(600 + 10 * i);
  dampings[330] = dampings[3];  // row 660 repeats row 6, one batch later
  doc["study"]["variables"][0]["values"] = dampings;
  ASSERT_GT(2 * dampings.size(), static_cast<size_t>(kSweepChunk));
  RunOptions options;
  options.out_dir = dir.string();
  options.plots = false;
  options.progress = false;
  options.threads = 2;
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  EXPECT_EQ(r.evaluations, 700);
  EXPECT_EQ(r.computed, 698);
  EXPECT_EQ(r.repeated, 2);
  const auto rows = ReadCsv(dir / "evaluations.csv");
  ASSERT_EQ(rows.size(), 701u);
  const auto& header = rows[0];
  const size_t stroke =
      std::find(header.begin(), header.end(), "/rms/front/suspension_stroke") - header.begin();
  const size_t source = std::find(header.begin(), header.end(), "source") - header.begin();
  ASSERT_LT(stroke, header.size());
  for (size_t i = 0; i < 700; ++i) {
    const auto& row = rows[i + 1];
    ASSERT_EQ(row[0], std::to_string(i));
    const double damping = dampings[i / 2], speed = i % 2 == 0 ? 10 : 20;
    EXPECT_EQ(std::stod(row[1]), damping);
    EXPECT_EQ(std::stod(row[2]), speed);
    const double expected = StrokeRms(damping, speed);
    EXPECT_NEAR(std::stod(row[stroke]), expected, 1e-8 * expected) << i;
    EXPECT_EQ(row[source], i == 660 || i == 661 ? "repeat" : "computed") << i;
  }
  // The best: the lowest heave acceleration of the rows within the stroke constraint.
  const size_t heave =
      std::find(header.begin(), header.end(), "/rms/body/heave_acceleration") - header.begin();
  ASSERT_LT(heave, header.size());
  size_t best = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    if (std::stod(rows[i][stroke]) > 0.012) continue;
    if (best == 0 || std::stod(rows[i][heave]) < std::stod(rows[best][heave])) best = i;
  }
  ASSERT_GT(best, 0u);
  EXPECT_EQ(r.summary["best"]["values"]["/vehicle/front/damping"].get<double>(), std::stod(rows[best][1]));
  EXPECT_EQ(r.summary["best"]["values"]["/road/speed"].get<double>(), std::stod(rows[best][2]));
  // The figure: each distinct damping once, in the listed order, both speeds, in mm.
  const auto fig = ReadCsv(dir / "stroke.csv");
  ASSERT_EQ(fig.size(), 1u + 349u);
  for (size_t k = 1; k < fig.size(); ++k) {
    const double damping = std::stod(fig[k][0]);
    EXPECT_EQ(damping, dampings[k - 1 < 330 ? k - 1 : k]) << k;
    EXPECT_NEAR(std::stod(fig[k][1]), 1000 * StrokeRms(damping, 10), 1e-8 * 1000 * StrokeRms(damping, 10));
    EXPECT_NEAR(std::stod(fig[k][2]), 1000 * StrokeRms(damping, 20), 1e-8 * 1000 * StrokeRms(damping, 20));
  }
}

TEST(RunStudy, MetricPointersAreCheckedAgainstTheEvaluateOutput) {
  auto error_of = [](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json doc = QuarterCarSweep();
    edit(doc);
    RunOptions options;
    options.out_dir = testing::FreshDir("runner_bad").string();
    options.plots = false;
    options.progress = false;
    try {
      RunStudy(ParseStudySpec(doc, ""), options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of([](auto& d) { d["study"]["objectives"][0]["metric"] = "/rms/body/heave"; })
                .rfind("/study/objectives/0/metric: \"/rms/body/heave\" is not allowed", 0),
            0u);
  EXPECT_EQ(error_of([](auto& d) { d["study"]["constraints"][0]["metric"] = "/rms/front"; })
                .rfind("/study/constraints/0/metric: ", 0),
            0u);
  // Passive design: no performance index.
  EXPECT_EQ(error_of([](auto& d) { d["study"]["figures"][0]["y"] = "/performance_index"; })
                .rfind("/study/figures/0/y: \"/performance_index\"", 0),
            0u);
}

// One variable with a known optimum: the quarter car's mean-square tyre deflection is
// q/(2 cs) [A + B cs^2] (docs/method.md §6), minimal at cs* = sqrt(A / B).
TEST(RunStudy, OptimizeFindsTheClosedFormOptimalDamping) {
  const double ms = 730 * 1.803 / (1.011 + 1.803), mu = 40, M = ms + mu, kt = 175500, ks = 19960;
  const double A = mu + ks * ks * M * M * M / (kt * kt * ms * ms) - 2 * ks * mu * M / (kt * ms);
  const double B = M * M / (kt * ms * ms);
  const double c_star = std::sqrt(A / B);
  nlohmann::json doc = QuarterCarSweep();
  doc["name"] = "opt";
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "initial": 1000,
                   "scale": "log"}],
    "objectives": [{"metric": "/rms/front/tyre_deflection"}],
    "optimizer": {"library": "nlopt", "algorithm": "LN_BOBYQA", "relative_tolerance": 1e-10}})");
  RunOptions options;
  options.out_dir = testing::FreshDir("runner_opt").string();
  options.plots = false;
  options.progress = false;
  for (const char* library : {"nlopt", "ipopt"}) {
    doc["study"]["optimizer"]["library"] = library;
    if (std::string(library) == "ipopt") doc["study"]["optimizer"].erase("algorithm");
    const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
    const auto& result = r.summary["result"];
    ASSERT_TRUE(result["success"].get<bool>()) << library << ": " << result.dump();
    const double c_opt = result["best"]["values"]["/vehicle/front/damping"];
    // The minimum is flat (quadratic): 1e-8 in the objective is ~1e-4 in cs.
    EXPECT_NEAR(c_opt, c_star, 2e-3 * c_star) << library;
    EXPECT_GT(r.evaluations, 3);
  }
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(options.out_dir) / "best_design.json"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(options.out_dir) / "convergence.csv"));
}

// Exact gradients: Ipopt reaches the same closed-form optimum as with central differences,
// in fewer evaluations (a gradient counts as one evaluation instead of 2 per variable).
TEST(RunStudy, ExactGradientsReachTheOptimumInFewerEvaluations) {
  const double ms = 730 * 1.803 / (1.011 + 1.803), mu = 40, M = ms + mu, kt = 175500, ks = 19960;
  const double A = mu + ks * ks * M * M * M / (kt * kt * ms * ms) - 2 * ks * mu * M / (kt * ms);
  const double B = M * M / (kt * ms * ms);
  const double c_star = std::sqrt(A / B);
  nlohmann::json doc = QuarterCarSweep();
  doc["name"] = "gradients";
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "initial": 1000,
                   "scale": "log"}],
    "objectives": [{"metric": "/rms/front/tyre_deflection"}],
    "optimizer": {"library": "ipopt", "relative_tolerance": 1e-10}})");
  long evaluations[2];
  double optimum[2];
  for (int route = 0; route < 2; ++route) {
    doc["study"]["optimizer"]["gradient"] = route == 0 ? "exact" : "finite_difference";
    RunOptions options;
    options.out_dir = testing::FreshDir(route == 0 ? "runner_exact" : "runner_fd").string();
    options.plots = false;
    options.progress = false;
    const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
    ASSERT_TRUE(r.summary["result"]["success"].get<bool>()) << r.summary["result"].dump();
    EXPECT_EQ(r.summary["optimizer"]["gradient"], route == 0 ? "exact" : "finite_difference");
    evaluations[route] = r.evaluations;
    optimum[route] = r.summary["result"]["best"]["values"]["/vehicle/front/damping"];
  }
  EXPECT_NEAR(optimum[0], c_star, 2e-3 * c_star);
  EXPECT_NEAR(optimum[1], c_star, 2e-3 * c_star);
  EXPECT_LT(evaluations[0], evaluations[1]);
}

// A metric without an exact derivative cannot drive an exact-gradient optimizer.
TEST(RunStudy, ExactGradientsNeedDifferentiableMetricsAndVariables) {
  nlohmann::json doc = QuarterCarSweep();
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "initial": 1000}],
    "objectives": [{"metric": "/controller/spectral_abscissa"}],
    "optimizer": {"library": "ipopt"}})");
  RunOptions options;
  options.out_dir = testing::FreshDir("runner_exact_bad").string();
  options.plots = false;
  options.progress = false;
  try {
    RunStudy(ParseStudySpec(doc, ""), options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/study/objectives/0/metric: \"/controller/spectral_abscissa\" "
                                          "is not allowed (expected a metric with an exact derivative",
                                          0),
              0u)
        << e.what();
  }
  doc["study"]["optimizer"]["gradient"] = "finite_difference";
  EXPECT_NO_THROW(RunStudy(ParseStudySpec(doc, ""), options));
}

// for_each: one optimization per speed, each reported with its own speed. The quarter car's
// optimal damping does not depend on the speed (q scales the objective), so every run must
// find the same cs*, and each run's best design must carry its for_each value.
TEST(RunStudy, ForEachReportsEveryRunWithItsOwnValue) {
  const double ms = 730 * 1.803 / (1.011 + 1.803), mu = 40, M = ms + mu, kt = 175500, ks = 19960;
  const double A = mu + ks * ks * M * M * M / (kt * kt * ms * ms) - 2 * ks * mu * M / (kt * ms);
  const double B = M * M / (kt * ms * ms);
  const double c_star = std::sqrt(A / B);
  nlohmann::json doc = QuarterCarSweep();
  doc["name"] = "for_each";
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "initial": 1000,
                   "scale": "log"}],
    "objectives": [{"metric": "/rms/front/tyre_deflection"}],
    "for_each": {"path": "/road/speed", "values": [10, 25]},
    "optimizer": {"library": "nlopt", "algorithm": "LN_BOBYQA", "relative_tolerance": 1e-10}})");
  RunOptions options;
  options.out_dir = testing::FreshDir("runner_for_each").string();
  options.plots = false;
  options.progress = false;
  const RunResult r = RunStudy(ParseStudySpec(doc, ""), options);
  const auto& runs = r.summary["runs"];
  ASSERT_EQ(runs.size(), 2u);
  for (size_t i = 0; i < runs.size(); ++i) {
    const double speed = i == 0 ? 10 : 25;
    EXPECT_EQ(runs[i]["for_each"]["value"].get<double>(), speed);
    EXPECT_EQ(runs[i]["best"]["design"]["road"]["speed"].get<double>(), speed) << i;
    EXPECT_NEAR(runs[i]["best"]["values"]["/vehicle/front/damping"].get<double>(), c_star,
                2e-3 * c_star);
  }
  const auto optimum = ReadCsv(std::filesystem::path(options.out_dir) / "optimum.csv");
  ASSERT_EQ(optimum.size(), 3u);
  EXPECT_EQ(optimum[1][0], "10");
  EXPECT_EQ(optimum[2][0], "25");
}

// The Monte Carlo figures: the linear column is the evaluate result, the simulation agrees
// with the band-limited column within its sampling error, and a rerun simulates nothing again.
TEST(RunStudy, MonteCarloFiguresAreStoredAndAgreeWithTheLinearModel) {
  nlohmann::json doc = testing::SeedSpec();
  doc["name"] = "mc";
  const int realizations = 8;
  doc["monte_carlo"] = {{"realizations", realizations}, {"duration", 42}, {"transient", 2},
                        {"seed", 7}};
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/control/preview_distance", "values": [0, 2]}],
    "monte_carlo": {"x": "/road/speed", "x_values": [20], "series": "/control/preview_distance",
                    "series_values": [2],
                    "figures": [{"name": "stroke_mc", "y": "/rms/front/suspension_stroke"}]}})");
  RunOptions options;
  options.out_dir = testing::FreshDir("runner_mc").string();
  options.plots = false;
  options.progress = false;
  const RunResult first = RunStudy(ParseStudySpec(doc, ""), options);
  EXPECT_EQ(first.summary["monte_carlo"]["computed"], 1);
  const auto rows = ReadCsv(std::filesystem::path(options.out_dir) / "stroke_mc.csv");
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[1].size(), 5u);
  // Seed vehicle at 20 m/s, P_d = 2 m: 7.9984 mm (docs/method.md §6; the SciPy route of
  // tests/reference/reference_values.py).
  EXPECT_NEAR(std::stod(rows[1][1]), 7.9984e-3, 1e-7);
  // Columns: x, equivalent linear, band-limited linear, simulated, its standard error. The
  // seed vehicle's springs are nearly linear (beta = gamma = 0.5 1/m against strokes of
  // millimetres), so the closure's error is far below the sampling error, and the
  // band-limited column has the simulation's road cut-off: the simulated rms lies within t
  // standard errors of it, t the Student quantile with R - 1 degrees of freedom at level
  // 1 - 1e-4 (t = 7.6: 0.7 % of the value here).
  const double simulated = std::stod(rows[1][3]), error = std::stod(rows[1][4]);
  EXPECT_GT(error, 0);
  const double t = StudentTQuantile(1 - 1e-4 / 2, realizations - 1);
  EXPECT_LT(t * error, 0.01 * simulated);  // informative
  EXPECT_NEAR(simulated, std::stod(rows[1][2]), t * error);
  const RunResult second = RunStudy(ParseStudySpec(doc, ""), options);
  EXPECT_EQ(second.summary["monte_carlo"]["computed"], 0);
  EXPECT_EQ(second.summary["monte_carlo"]["from_store"], 1);
  EXPECT_EQ(ReadCsv(std::filesystem::path(options.out_dir) / "stroke_mc.csv"), rows);
}

// The road PSD figure is drawn again on every run: a rerun into the same folder after the road
// changed shows the new road (a file kept from the first run would show the old one).
TEST(RunStudy, TheRoadPsdFigureFollowsTheDesignOnARerun) {
  nlohmann::json doc = testing::SeedSpec();
  doc["name"] = "psd";
  doc["monte_carlo"] = {{"realizations", 2}, {"duration", 4}, {"transient", 1}, {"seed", 7}};
  doc["study"] = nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/control/preview_distance", "values": [0]}],
    "monte_carlo": {"x": "/road/speed", "x_values": [20], "series": "/control/preview_distance",
                    "series_values": [0], "psd_figure": "road_psd",
                    "figures": [{"name": "stroke_mc", "y": "/rms/front/suspension_stroke"}]}})");
  RunOptions options;
  options.out_dir = testing::FreshDir("runner_psd").string();
  options.plots = false;
  options.progress = false;
  const std::filesystem::path psd = std::filesystem::path(options.out_dir) / "road_psd.csv";
  RunStudy(ParseStudySpec(doc, ""), options);
  const auto first = ReadCsv(psd);
  RunStudy(ParseStudySpec(doc, ""), options);
  EXPECT_EQ(ReadCsv(psd), first);  // the same design: the same draws
  const double roughness = doc["road"]["roughness"].get<double>();
  doc["road"]["roughness"] = 4 * roughness;
  RunStudy(ParseStudySpec(doc, ""), options);
  const auto second = ReadCsv(psd);
  ASSERT_EQ(second.size(), first.size());
  // Column 2, the simulated displacement PSD at a frequency in the band: 4 times the roughness.
  const size_t row = first.size() / 8;
  EXPECT_NEAR(std::stod(second[row][2]) / std::stod(first[row][2]), 4.0, 1e-7) << first[row][0];
}

}  // namespace
}  // namespace halfcar
