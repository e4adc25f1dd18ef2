// A design whose spring comes from a fit ("from_fit") stays complete wherever it is written:
// a study run into a folder two levels down writes a best_design.json that evaluates from
// there (and after the fit file is gone), with the fitted values inline and the fit named by
// its path and SHA-256; the spec echo of evaluate and simulate records those values too.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "spec/json_reader.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunHalfcar;

class FromFitProvenance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("halfcar_from_fit_provenance_" + testing::UniqueTag());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "fit_rear");
    fs::create_directories(dir_ / "studies");
    fit_ = RunHalfcar("fit " + testing::StudiesDir() + "/fit_example.json --no-plots -o " +
                      (dir_ / "fit_rear" / "fit.json").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override { ASSERT_EQ(fit_.exit_code, 0) << fit_.err; }

  static fs::path FitFile() { return dir_ / "fit_rear" / "fit.json"; }
  static json Fit() { return ReadJsonFile(FitFile().string()); }

  // The checksum coreutils gives the fit file.
  static std::string Sha256sum(const fs::path& file) {
    FILE* pipe = popen(("sha256sum " + file.string()).c_str(), "r");
    char digest[65] = {};
    const size_t n = pipe ? std::fread(digest, 1, 64, pipe) : 0;
    if (pipe) pclose(pipe);
    return n == 64 ? std::string(digest) : "";
  }

  // The seed vehicle with the rear spring from the fit, as a study in dir/studies names it.
  static json RearFromFit(const std::string& relative) {
    json spec = testing::SeedSpec();
    json& rear = spec["vehicle"]["rear"];
    for (const char* key : {"stiffness", "alpha", "damping", "bouc_wen"}) rear.erase(key);
    rear["from_fit"] = relative;
    return spec;
  }

  static fs::path Write(const fs::path& file, const json& doc) {
    fs::create_directories(file.parent_path());
    std::ofstream(file) << doc.dump(2);
    return file;
  }

  // The rear spring of `spec` is exactly the fit's, and the fit is named with its checksum.
  static void ExpectTheFitInline(const json& rear) {
    const json fit = Fit();
    EXPECT_FALSE(rear.contains("from_fit"));
    EXPECT_EQ(rear["stiffness"], fit["suspension"]["stiffness"]);
    EXPECT_EQ(rear["alpha"], fit["suspension"]["alpha"]);
    EXPECT_EQ(rear["damping"], fit["suspension"]["damping"]);
    EXPECT_EQ(rear["bouc_wen"], fit["bouc_wen"]);
    EXPECT_EQ(rear["fitted_from"]["file"], fs::absolute(FitFile()).lexically_normal().string());
    const std::string sha = Sha256sum(FitFile());
    ASSERT_EQ(sha.size(), 64u);
    EXPECT_EQ(rear["fitted_from"]["sha256"], sha);
  }

  static inline fs::path dir_;
  static inline testing::CliResult fit_;
};

// The regression: `halfcar run studies/opt_fitted.json -o out/deep/opt_fitted` and then
// `halfcar evaluate out/deep/opt_fitted/best_design.json`, which failed because the copied
// "from_fit": "../fit_rear/fit.json" named a file that does not exist from there.
TEST_F(FromFitProvenance, TheBestDesignOfAStudyTwoLevelsDownEvaluatesFromThere) {
  json study = RearFromFit("../fit_rear/fit.json");
  study["name"] = "opt_fitted";
  study["study"] = json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "optimizer": {"library": "nlopt", "algorithm": "LN_COBYLA", "max_evaluations": 10}})");
  const fs::path file = Write(dir_ / "studies" / "opt_fitted.json", study);
  const fs::path out = dir_ / "out" / "deep" / "opt_fitted";
  const auto run = RunHalfcar("run " + file.string() + " -o " + out.string() + " --quiet --no-plots");
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const json best = ReadJsonFile((out / "best_design.json").string());
  ExpectTheFitInline(best["vehicle"]["rear"]);
  const auto evaluated = RunHalfcar("evaluate " + (out / "best_design.json").string());
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;

  // The same numbers as the study design with the from_fit reference, read where it resolves.
  json original = RearFromFit("fit_rear/fit.json");
  original["vehicle"]["front"]["damping"] = best["vehicle"]["front"]["damping"];
  const auto reference = RunHalfcar("evaluate " + Write(dir_ / "reference.json", original).string());
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  EXPECT_EQ(json::parse(evaluated.out)["rms"], json::parse(reference.out)["rms"]);
  EXPECT_EQ(json::parse(evaluated.out)["rms"]["body"]["heave_acceleration"],
            ReadJsonFile((out / "summary.json").string())["result"]["best"]["metrics"]
                ["/rms/body/heave_acceleration"]);

  // Complete without the fit file: moved elsewhere, the best design still evaluates alike.
  const fs::path copy = dir_ / "elsewhere" / "best.json";
  fs::create_directories(copy.parent_path());
  fs::copy_file(out / "best_design.json", copy);
  fs::rename(FitFile(), dir_ / "fit_rear" / "moved.json");
  const auto moved = RunHalfcar("evaluate " + copy.string());
  fs::rename(dir_ / "fit_rear" / "moved.json", FitFile());
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  EXPECT_EQ(json::parse(moved.out)["rms"], json::parse(evaluated.out)["rms"]);
}

TEST_F(FromFitProvenance, TheSpecEchoRecordsTheSpringValuesUsed) {
  const json spec = RearFromFit("fit_rear/fit.json");
  const auto r = RunHalfcar("evaluate " + Write(dir_ / "echo.json", spec).string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  ExpectTheFitInline(doc["spec"]["vehicle"]["rear"]);
  EXPECT_EQ(doc["spec"]["vehicle"]["front"], spec["vehicle"]["front"]);  // the rest as given
  // The echo is itself a spec that gives the same result anywhere.
  const auto again = RunHalfcar("evaluate " + Write(dir_ / "far" / "away" / "echo.json", doc["spec"]).string());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out)["rms"], doc["rms"]);

  // An override next to from_fit stays, the rest comes from the fit.
  json overridden = spec;
  overridden["vehicle"]["rear"]["damping"] = 1500;
  const auto o = RunHalfcar("evaluate " + Write(dir_ / "override.json", overridden).string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const json rear = json::parse(o.out)["spec"]["vehicle"]["rear"];
  EXPECT_EQ(rear["damping"], 1500);
  EXPECT_EQ(rear["stiffness"], Fit()["suspension"]["stiffness"]);

  // simulate's echo, and that of its equivalent-linear block, alike.
  json mc = spec;
  mc["monte_carlo"] = {{"realizations", 2}, {"duration", 2}, {"transient", 0.5}};
  const auto s = RunHalfcar("simulate " + Write(dir_ / "simulate.json", mc).string() + " --quiet");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  ExpectTheFitInline(json::parse(s.out)["spec"]["vehicle"]["rear"]);
  ExpectTheFitInline(json::parse(s.out)["equivalent_linear"]["spec"]["vehicle"]["rear"]);
}

TEST_F(FromFitProvenance, AProvenanceRecordIsCheckedForFormAndNotAllowedBesideFromFit) {
  json spec = RearFromFit("fit_rear/fit.json");
  spec["vehicle"]["rear"]["fitted_from"] = {{"file", "x"}, {"sha256", std::string(64, 'a')}};
  auto r = RunHalfcar("evaluate " + Write(dir_ / "both.json", spec).string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("halfcar evaluate: error: /vehicle/rear/fitted_from: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("no fitted_from beside from_fit"), std::string::npos) << r.err;
  json inline_spec = testing::SeedSpec();
  inline_spec["vehicle"]["rear"]["fitted_from"] = {{"file", "x"}, {"sha256", "not a checksum"}};
  r = RunHalfcar("evaluate " + Write(dir_ / "sha.json", inline_spec).string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "halfcar evaluate: error: /vehicle/rear/fitted_from/sha256: \"not a checksum\" is not "
                   "allowed (expected a SHA-256 checksum: 64 lower-case hexadecimal digits)\n");
}

}  // namespace
}  // namespace halfcar
