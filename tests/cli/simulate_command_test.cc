// End-to-end: halfcar simulate.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

using testing::RunHalfcarMerged;

fs::path WriteSpec(const std::string& name, const nlohmann::json& monte_carlo) {
  const fs::path dir = fs::temp_directory_path() / ("halfcar_simulate_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  nlohmann::json spec = testing::SeedSpec();
  spec["monte_carlo"] = monte_carlo;
  std::ofstream(dir / "spec.json") << spec.dump(1);
  return dir;
}

// Histories are kept in memory (about 1 kB per step): a realization too long for them is
// refused before anything runs, and without --histories the same spec is allowed.
TEST(SimulateCommand, HistoriesOfATooLongRealizationAreRefusedUpFront) {
  const fs::path dir = WriteSpec("long_histories", {{"realizations", 2}, {"duration", 3000}});
  const auto r = RunHalfcarMerged("simulate " + (dir / "spec.json").string() + " --histories " +
                                  (dir / "hist").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "halfcar simulate: error: --histories: a realization of 3000000 steps is too long to "
            "keep its time histories (at most 2e+06 steps, about 1 kB each in memory); shorten "
            "monte_carlo.duration or leave the histories out\n");
  EXPECT_FALSE(fs::exists(dir / "hist"));
}

TEST(SimulateCommand, WritesResultAndHistories) {
  const fs::path dir = WriteSpec("ok", {{"realizations", 2}, {"duration", 6}, {"transient", 1},
                                        {"seed", 9}, {"threads", 2}});
  const auto r = RunHalfcarMerged("simulate " + (dir / "spec.json").string() + " -o " +
                     (dir / "out.json").string() + " --histories " + (dir / "hist").string() +
                     " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet, result in the file
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "out.json"));
  for (const char* key : {"rms", "rms_stderr", "rms_ci95", "equivalent_linear",
                          "band_limited_linear", "monte_carlo", "realizations", "seed", "spec",
                          "version"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["realizations"], 2);
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["spec"]["monte_carlo"]["duration"], 6);
  EXPECT_EQ(j["monte_carlo"]["road_sampling"], "fft");
  for (const char* axle : {"front", "rear"}) {
    for (const char* q : {"tyre_deflection", "suspension_stroke", "control_force",
                          "hysteretic_displacement", "stroke_velocity"}) {
      const double rms = j["rms"][axle][q], lo = j["rms_ci95"][axle][q][0],
                   hi = j["rms_ci95"][axle][q][1];
      EXPECT_GT(rms, 0) << axle << q;
      EXPECT_LE(lo, rms);
      EXPECT_GE(hi, rms);
      EXPECT_GE(j["rms_stderr"][axle][q].get<double>(), 0.0);
      EXPECT_TRUE(j["equivalent_linear"]["rms"][axle].contains(q));
      EXPECT_LT(j["band_limited_linear"]["rms"][axle][q].get<double>(),
                j["equivalent_linear"]["rms"][axle][q].get<double>() * (1 + 1e-9));
    }
  }
  EXPECT_TRUE(j["rms"]["body"].contains("heave_acceleration"));
  EXPECT_TRUE(j["rms_ci95"]["body"]["pitch_acceleration"].is_array());
  // Histories: header with units, one row per step.
  std::ifstream hist(dir / "hist" / "first_realization.csv");
  std::string header, line;
  std::getline(hist, header);
  EXPECT_EQ(header.rfind("time_s,road_front_m,road_rear_m,", 0), 0u) << header;
  EXPECT_NE(header.find("front_control_force_N"), std::string::npos);
  int rows = 0;
  while (std::getline(hist, line)) ++rows;
  EXPECT_EQ(rows, 6001);
  std::ifstream psd(dir / "hist" / "road_psd.csv");
  std::getline(psd, header);
  EXPECT_EQ(header.rfind("frequency_hz,frequency_rad_per_s,displacement_psd_m2_per_rad_per_s", 0), 0u);
}

TEST(SimulateCommand, BadMonteCarloInputExitsWithTwoAndNamesThePath) {
  const fs::path dir = WriteSpec("bad", {{"realizations", 2}, {"transient", 200}});
  const auto r = RunHalfcarMerged("simulate " + (dir / "spec.json").string() + " -o " + (dir / "out.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "halfcar simulate: error: /monte_carlo/transient: 200 is not allowed (expected a "
            "number < duration = 100 s (at least one step must be kept))\n");
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  const fs::path dir2 = WriteSpec("bad_key", {{"actuatr", "active"}});
  const auto r2 = RunHalfcarMerged("simulate " + (dir2 / "spec.json").string());
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.output.find("/monte_carlo/actuatr: unknown key"), std::string::npos) << r2.output;
}

}  // namespace
}  // namespace halfcar
