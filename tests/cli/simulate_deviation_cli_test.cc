// `halfcar simulate`'s deviation block, end to end: every entry is recomputed here from the
// document's own Monte Carlo, standard-error and band-limited trees (relative = MC / reference
// - 1, in standard errors (MC - reference) / s.e.), one stderr line summarizes it, and a design
// whose spring the equivalent linearization does not describe names its outputs beyond 3
// standard errors and 5 % in a warning.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "spec/json_pointer.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunHalfcar;


// Checks each deviation entry against the trees it is made of; returns the pointers beyond.
std::vector<std::string> CheckDeviation(const json& doc) {
  const json& deviation = doc["deviation"];
  std::vector<std::string> beyond;
  const std::vector<std::string> leaves = NumericLeaves(deviation["relative"]);
  EXPECT_GT(leaves.size(), 20u);
  for (const std::string& p : leaves) {
    SCOPED_TRACE(p);
    const json::json_pointer at(p);
    const double mc = doc.at(at).get<double>();
    const double ref = doc["band_limited_linear"].at(at).get<double>();
    const std::string tree = p.substr(1, p.find('/', 1) - 1);
    const json::json_pointer se_at("/" + tree + "_stderr" + p.substr(p.find('/', 1)));
    const double se = doc.at(se_at).get<double>();
    const json& rel = deviation["relative"].at(at);
    const json& z = deviation["standard_errors"].at(at);
    if (ref != 0) {
      EXPECT_NEAR(rel.get<double>(), mc / ref - 1, 1e-12);
    } else {
      EXPECT_TRUE(rel.is_null());
    }
    if (se > 0) {
      EXPECT_NEAR(z.get<double>(), (mc - ref) / se, 1e-9 * std::max(1.0, std::abs((mc - ref) / se)));
    } else {
      EXPECT_TRUE(z.is_null());
    }
    if (!rel.is_null() && !z.is_null() && std::abs(mc / ref - 1) > 0.05 && std::abs((mc - ref) / se) > 3) {
      beyond.push_back(p);
    }
    EXPECT_EQ(doc["units"]["/deviation/relative" + p], "-");
  }
  EXPECT_EQ(deviation["beyond"], json(beyond));
  return beyond;
}

TEST(SimulateDeviation, TheSeedDesignAgreesAndOneLineSaysSo) {
  const fs::path dir = testing::FreshDir("deviation_seed");
  json spec = testing::SeedSpec();
  spec["monte_carlo"] = {{"realizations", 4}, {"duration", 20}, {"transient", 2}, {"seed", 3}};
  const auto r = RunHalfcar("simulate " + testing::WriteJsonFile(dir, "seed.json", spec).string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_TRUE(CheckDeviation(doc).empty());
  EXPECT_EQ(doc["warnings"], json::array());
  const std::string summary = doc["deviation"]["summary"].get<std::string>();
  EXPECT_EQ(summary.rfind("Monte Carlo agrees with the band-limited linear reference in all ", 0), 0u) << summary;
  EXPECT_EQ(r.err, "halfcar simulate: " + summary + "\n");
  // --quiet: no summary line.
  const auto quiet = RunHalfcar("simulate " + (dir / "seed.json").string() + " --quiet");
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(json::parse(quiet.out)["deviation"], doc["deviation"]);
}

// A seeded error: springs far from linear (a low bound of the hysteretic displacement, on a
// rough road), whose equivalent linearization misses the simulated z. The deviation names them
// in a warning, and the stderr line is that warning.
TEST(SimulateDeviation, ASpringTheLinearizationMissesIsNamed) {
  const fs::path dir = testing::FreshDir("deviation_hysteretic");
  json spec = testing::SeedSpec();
  for (const char* axle : {"front", "rear"}) {
    spec["vehicle"][axle]["alpha"] = 0.2;
    spec["vehicle"][axle]["bouc_wen"] = {{"A", 1.0}, {"beta", 200.0}, {"gamma", 200.0}, {"n", 1.0}};
  }
  spec["monte_carlo"] = {{"realizations", 4}, {"duration", 20}, {"transient", 2}, {"seed", 3}};
  const auto r = RunHalfcar("simulate " + testing::WriteJsonFile(dir, "hysteretic.json", spec).string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  const std::vector<std::string> beyond = CheckDeviation(doc);
  ASSERT_FALSE(beyond.empty()) << doc["deviation"].dump();
  const std::string summary = doc["deviation"]["summary"].get<std::string>();
  EXPECT_EQ(summary.rfind("Monte Carlo differs from the band-limited linear reference by more "
                          "than 3 standard errors and 5 % in " + std::to_string(beyond.size()) + " of ",
                          0),
            0u)
      << summary;
  for (const std::string& p : beyond) EXPECT_NE(summary.find(p + " "), std::string::npos) << p;
  bool warned = false;
  for (const auto& w : doc["warnings"]) warned = warned || w == summary;
  EXPECT_TRUE(warned);
  EXPECT_NE(r.err.find("halfcar simulate: warning: " + summary + "\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("halfcar simulate: Monte Carlo agrees"), std::string::npos);
}

}  // namespace
}  // namespace halfcar
