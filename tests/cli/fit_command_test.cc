// End-to-end: halfcar fit on CSV files written from the simulator.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fitting/synthetic_loops.h"
#include "support/fit_loops.h"
#include "support/skip.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

// The result file's keys, one place each.
constexpr const char* kParameters = "parameters";
constexpr const char* kStdErrors = "std_errors";
constexpr const char* kLoops = "loops";
constexpr const char* kInitialZ = "initial_z";
constexpr const char* kInitialZStdError = "initial_z_std_error";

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
  // Every estimated parameter, and each loop's z(0) (0 in the simulator), within 4 of its
  // standard errors of the truth: 9 comparisons, each failing by chance with probability
  // 6e-5 for a Gaussian estimate (FitCommand.StandardErrorsAreWhatTheNoiseGives bounds the
  // standard errors themselves).
  const SharedVector truth = Truth();
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    if (p == fit_parameter::kA) continue;  // fixed
    const double est = j[kParameters][ParamName(p)], se = j[kStdErrors][ParamName(p)];
    ASSERT_GT(se, 0.0) << ParamName(p);
    EXPECT_LE(std::abs(est - truth[p]), 4 * se) << ParamName(p) << " = " << est << " +- " << se;
  }
  for (const auto& loop : j[kLoops]) {
    const double z0 = loop[kInitialZ], se = loop[kInitialZStdError];
    ASSERT_GT(se, 0.0);
    EXPECT_LE(std::abs(z0), 4 * se) << z0 << " +- " << se;
  }
  EXPECT_EQ(j["suspension"]["stiffness"], j["parameters"]["stiffness"]);
  EXPECT_EQ(j["bouc_wen"]["gamma"], j["parameters"]["gamma"]);
  EXPECT_EQ(j["correlation"]["matrix"].size(), j["correlation"]["parameters"].size());
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    for (int l = 0; l < 2; ++l) {
      const std::string svg = "fit_loop" + std::to_string(l + 1) + ".svg";
      EXPECT_EQ(j["loops"][l]["plot"], svg);  // SVG by default, relative to the result file
      EXPECT_TRUE(fs::exists(dir / "out" / svg)) << svg;
    }
  }
}

// The standard errors the fit reports are the ones its noise gives. With z(0) held at the
// simulator's 0, A at 1 and n at its true value, six parameters are estimated and the reported
// covariance is
//   s^2 (J'J)^-1,  s^2 = RSS / (N - 6),
// J the Jacobian of the model force at the estimate. The prediction takes J by central
// differences of the test-rig simulator (SimulateLoop: its own integrator, no code shared
// with the fit) at the reported estimate, and the expected s^2 from the noise each loop was
// given (1 % of its clean force range, sigma_l): with H = J (J'J)^-1 J' and h_l the trace of H
// over loop l's rows,
//   E[RSS] = sum_l sigma_l^2 (n_l - h_l),   var(RSS) ~ 2 sum_l sigma_l^4 (n_l - h_l).
// Everything but s is then fixed, so reported / predicted = s / sqrt(E[s^2]) up to the
// differences between the two integrators (about 1e-5 of the force); its relative standard
// deviation is sqrt(var(RSS)) / (2 E[RSS]) (1.5 % here), and the check allows 4 of them.
// Estimates are also within 4 sigma of the truth (6 comparisons). n is held because with it
// free, gamma (in m^-n) and n are correlated to 0.998 along a curved valley, across which a
// covariance, linear by nature, no longer describes the scatter of the estimates: at this
// noise gamma then misses the truth by more than 4 of its standard errors, though they are
// what the noise gives.
TEST(FitCommand, StandardErrorsAreWhatTheNoiseGives) {
  SharedVector truth{};
  truth[fit_parameter::kStiffness] = 20000; truth[fit_parameter::kAlpha] = 0.6;
  truth[fit_parameter::kDamping] = 800; truth[fit_parameter::kA] = 1;
  truth[fit_parameter::kBeta] = 700; truth[fit_parameter::kGamma] = 2100;
  truth[fit_parameter::kN] = 1.5; truth[fit_parameter::kForceOffset] = 15;
  const double noise = 0.01, amplitudes[2] = {0.006, 0.015};
  const fs::path dir = testing::FreshDir("fit_cli_sigma");
  fs::create_directories(dir / "data");
  std::vector<SyntheticLoopSpec> specs;
  for (int l = 0; l < 2; ++l) {
    SyntheticLoopSpec spec;
    spec.amplitude = amplitudes[l]; spec.samples = 1500; spec.force_noise = noise; spec.seed = 60 + l;
    specs.push_back(spec);
    testing::WriteCsv(SimulateLoop(truth, spec), dir / "data" / ("loop" + std::to_string(l) + ".csv"));
  }
  std::ofstream(dir / "FIT.json") << R"({"loops": [
      {"file": "data/loop0.csv", "time": "time", "displacement": "stroke", "force": "load"},
      {"file": "data/loop1.csv", "time": "time", "displacement": "stroke", "force": "load"}],
    "fixed": {"A": 1.0, "n": 1.5, "initial_z": 0}})";
  const auto r = testing::Run("fit " + (dir / "FIT.json").string() + " --no-plots -o " +
                              (dir / "out" / "fit.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "out" / "fit.json"));

  std::vector<int> free;
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    if (p != fit_parameter::kA && p != fit_parameter::kN) free.push_back(p);
  }
  SharedVector estimate{};
  for (int p = 0; p < fit_parameter::kNumShared; ++p) estimate[p] = j[kParameters][ParamName(p)];
  // The clean model force of every loop at parameters q, stacked.
  auto force = [&](const SharedVector& q) {
    std::vector<double> f;
    for (SyntheticLoopSpec spec : specs) {
      spec.force_noise = 0;
      const LoopData loop = SimulateLoop(q, spec);
      f.insert(f.end(), loop.force.begin(), loop.force.end());
    }
    return Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size())).eval();
  };
  const Eigen::Index rows = force(estimate).size(), q = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd J(rows, q);
  for (Eigen::Index c = 0; c < q; ++c) {
    const int p = free[static_cast<size_t>(c)];
    const double h = 1e-5 * std::max(std::abs(estimate[p]), 1.0);
    SharedVector up = estimate, down = estimate;
    up[p] += h;
    down[p] -= h;
    J.col(c) = (force(up) - force(down)) / (2 * h);
  }
  const Eigen::MatrixXd gram_inverse = (J.transpose() * J).inverse();
  const Eigen::MatrixXd hat_rows = (J * gram_inverse).cwiseProduct(J);  // row sums: diag(H)
  double expected_rss = 0, rss_variance = 0;
  Eigen::Index row = 0;
  for (const SyntheticLoopSpec& spec : specs) {
    SyntheticLoopSpec clean = spec;
    clean.force_noise = 0;
    const LoopData loop = SimulateLoop(truth, clean);
    const auto [lo, hi] = std::minmax_element(loop.force.begin(), loop.force.end());
    const double sigma = noise * (*hi - *lo);
    const Eigen::Index n = static_cast<Eigen::Index>(loop.size());
    const double h = hat_rows.middleRows(row, n).sum();
    expected_rss += sigma * sigma * (static_cast<double>(n) - h);
    rss_variance += 2 * std::pow(sigma, 4) * (static_cast<double>(n) - h);
    row += n;
  }
  const double expected_s2 = expected_rss / static_cast<double>(rows - q);
  const double relative_sd = std::sqrt(rss_variance) / (2 * expected_rss);
  ASSERT_LT(relative_sd, 0.02);  // the bound below is informative (8 % or better)
  for (Eigen::Index c = 0; c < q; ++c) {
    const int p = free[static_cast<size_t>(c)];
    const double reported = j[kStdErrors][ParamName(p)];
    const double predicted = std::sqrt(expected_s2 * gram_inverse(c, c));
    EXPECT_NEAR(reported / predicted, 1.0, 4 * relative_sd)
        << ParamName(p) << ": reported " << reported << ", predicted " << predicted;
    EXPECT_LE(std::abs(estimate[p] - truth[p]), 4 * reported)
        << ParamName(p) << " = " << estimate[p] << " +- " << reported << ", true " << truth[p];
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
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) HALFCAR_SKIP_TEST("gnuplot not installed");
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
