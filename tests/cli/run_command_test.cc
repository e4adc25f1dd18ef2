// `halfcar run` end to end: exit codes and messages for bad studies, and resuming a killed run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "spec/json_reader.h"
#include "study/evaluation_store.h"
#include "study/output_lock.h"
#include "support/plugin_dir.h"
#include "support/skip.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code;
  std::string err;
};

Outcome RunCli(const std::string& args, const fs::path& dir) {
  const std::string err = (dir / "stderr.txt").string();
  const std::string command = std::string(HALFCAR_BINARY) + " run " + args + " >/dev/null 2>" + err;
  const int status = std::system(command.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}


const nlohmann::json kOptimize = nlohmann::json::parse(R"({
  "kind": "optimize",
  "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 3}],
  "objectives": [{"metric": "/rms/body/heave_acceleration"}],
  "optimizer": {"library": "nlopt", "algorithm": "LN_COBYLA", "max_evaluations": 5}})");

TEST(RunCommand, BadStudiesExitTwoWithOneLineNamingThePath) {
  const fs::path dir = testing::FreshDir("cli_bad");
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string expected_start;
  };
  const std::vector<Case> cases = {
      {[](auto& s) { s["variables"][0]["path"] = "/control/nothing/here"; },
       "halfcar run: error: /study/variables/0/path: \"/control/nothing/here\" is not allowed"},
      {[](auto& s) { s["variables"][0]["path"] = "/control/law"; },
       "halfcar run: error: /study/variables/0/path: \"/control/law\" is not allowed"},
      {[](auto& s) { s["variables"][0]["lower"] = 5; }, "halfcar run: error: /study/variables/0: "},
      {[](auto& s) { s["optimizer"]["algorithm"] = "LN_COBYLAX"; },
       "halfcar run: error: /study/optimizer/algorithm: \"LN_COBYLAX\" is not allowed"},
      {[](auto& s) { s["objectives"][0]["metric"] = "/rms/body/heave"; },
       "halfcar run: error: /study/objectives/0/metric: \"/rms/body/heave\" is not allowed"},
      // The seed design has no body points: a comfort metric at one does not exist.
      {[](auto& s) { s["objectives"][0]["metric"] = "/comfort/driver/total_value"; },
       "halfcar run: error: /study/objectives/0/metric: \"/comfort/driver/total_value\" is not "
       "allowed"},
      // The closed loop's spectral abscissa has no exact derivative: a gradient optimizer is
      // told what to use.
      {[](auto& s) {
         s["objectives"][0]["metric"] = "/controller/spectral_abscissa";
         s["optimizer"] = {{"library", "ipopt"}, {"max_evaluations", 5}};
       },
       "halfcar run: error: /study/objectives/0/metric: \"/controller/spectral_abscissa\" is not "
       "allowed (expected a metric with an exact derivative"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    nlohmann::json study = kOptimize;
    cases[i].edit(study);
    const fs::path file = testing::WriteJsonFile(dir, "bad" + std::to_string(i) + ".json", testing::StudyWith(study));
    const fs::path out = dir / ("out" + std::to_string(i));
    const Outcome o = RunCli(file.string() + " --quiet -o " + out.string(), dir);
    EXPECT_EQ(o.exit_code, 2) << i << ": " << o.err;
    EXPECT_EQ(o.err.rfind(cases[i].expected_start, 0), 0u) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
  }
  const Outcome missing = RunCli((dir / "nope.json").string(), dir);
  EXPECT_EQ(missing.exit_code, 2);
  // A figure format that is neither: bad usage, one line naming the option, before any file.
  const fs::path file = testing::WriteJsonFile(dir, "good.json", testing::StudyWith(kOptimize));
  const Outcome format = RunCli(file.string() + " --plot-format gif -o " + (dir / "gif").string(), dir);
  EXPECT_EQ(format.exit_code, 2) << format.err;
  EXPECT_EQ(format.err, "halfcar: error: --plot-format: gif not in {png,svg}\n");
  EXPECT_FALSE(fs::exists(dir / "gif"));
}

// NSGA-II is a plugin (halfcar_nsga2.so, the only part linking pagmo2). Without it an NSGA-II
// study is refused before it creates any file, with where it was looked for; with it, the
// same study runs (the plugin found through the build tree, as an installed binary finds its
// own through its install tree).
TEST(RunCommand, Nsga2WithoutItsPluginIsAnInstallationErrorBeforeAnyFile) {
  const fs::path dir = testing::FreshDir("cli_nsga2_plugin");
  nlohmann::json study = nlohmann::json::parse(R"({
    "kind": "pareto",
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
    "pareto": {"method": "nsga2", "points": 8, "generations": 2, "seed": 3}})");
  const fs::path file = testing::WriteJsonFile(dir, "nsga2.json", testing::StudyWith(study, "nsga2"));
  const fs::path empty = testing::PluginDirWithout(dir / "no_plugins", "halfcar_nsga2.so", HALFCAR_BINARY);
  ::setenv("HALFCAR_PLUGIN_DIR", empty.c_str(), 1);
  const Outcome missing = RunCli(file.string() + " --quiet -o " + (dir / "without").string(), dir);
  ::unsetenv("HALFCAR_PLUGIN_DIR");
  EXPECT_EQ(missing.exit_code, 4) << missing.err;
  EXPECT_EQ(missing.err.rfind("halfcar run: installation error: the NSGA-II plugin "
                              "halfcar_nsga2.so is not installed (looked for " +
                                  (empty / "halfcar_nsga2.so").string() + ")",
                              0),
            0u)
      << missing.err;
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "without" / "evaluations.sqlite"));

  // A file of that name that is no plugin of this version is refused as such.
  std::ofstream(empty / "halfcar_nsga2.so") << "not a shared object";
  ::setenv("HALFCAR_PLUGIN_DIR", empty.c_str(), 1);
  const Outcome broken = RunCli(file.string() + " --quiet -o " + (dir / "broken").string(), dir);
  ::unsetenv("HALFCAR_PLUGIN_DIR");
  EXPECT_EQ(broken.exit_code, 4) << broken.err;
  EXPECT_NE(broken.err.find("cannot load the NSGA-II plugin"), std::string::npos) << broken.err;
  EXPECT_EQ(std::count(broken.err.begin(), broken.err.end(), '\n'), 1) << broken.err;

  const Outcome found = RunCli(file.string() + " --quiet -o " + (dir / "with").string(), dir);
  EXPECT_EQ(found.exit_code, 0) << found.err;
  EXPECT_TRUE(fs::exists(dir / "with" / "pareto.csv"));
}

// Ipopt is a plugin too (halfcar_ipopt.so): an Ipopt study without it is refused before any
// file, for an optimization and for the single-objective runs of a Pareto sweep; NLopt needs
// no plugin and runs.
TEST(RunCommand, IpoptWithoutItsPluginIsAnInstallationErrorBeforeAnyFile) {
  const fs::path dir = testing::FreshDir("cli_ipopt_plugin");
  const fs::path empty = testing::PluginDirWithout(dir / "no_plugins", "halfcar_ipopt.so", HALFCAR_BINARY);
  const std::string expected =
      "halfcar run: installation error: the Ipopt plugin halfcar_ipopt.so is not installed "
      "(looked for " + (empty / "halfcar_ipopt.so").string() +
      "); reinstall halfcar or set HALFCAR_PLUGIN_DIR to its directory\n";
  const nlohmann::json optimize = nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "optimizer": {"library": "ipopt", "max_evaluations": 8}})");
  nlohmann::json pareto = nlohmann::json::parse(R"({
    "kind": "pareto",
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
    "pareto": {"method": "weighted_sum", "points": 3},
    "optimizer": {"library": "ipopt", "max_evaluations": 8}})");
  int index = 0;
  for (const nlohmann::json& study : {optimize, pareto}) {
    const std::string name = "study" + std::to_string(index++);
    const fs::path file = testing::WriteJsonFile(dir, name + ".json", testing::StudyWith(study, name));
    ::setenv("HALFCAR_PLUGIN_DIR", empty.c_str(), 1);
    const Outcome missing = RunCli(file.string() + " --quiet -o " + (dir / name).string(), dir);
    ::unsetenv("HALFCAR_PLUGIN_DIR");
    EXPECT_EQ(missing.exit_code, 4) << missing.err;
    EXPECT_EQ(missing.err, expected);
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  }
  const fs::path file = testing::WriteJsonFile(dir, "found.json", testing::StudyWith(optimize, "found"));
  const Outcome found = RunCli(file.string() + " --quiet --no-plots -o " + (dir / "found").string(), dir);
  EXPECT_EQ(found.exit_code, 0) << found.err;
  EXPECT_TRUE(fs::exists(dir / "found" / "summary.json"));
  nlohmann::json nlopt = optimize;
  nlopt["optimizer"] = {{"library", "nlopt"}, {"algorithm", "LN_COBYLA"}, {"max_evaluations", 5}};
  const fs::path nlopt_file = testing::WriteJsonFile(dir, "nlopt.json", testing::StudyWith(nlopt, "nlopt"));
  ::setenv("HALFCAR_PLUGIN_DIR", empty.c_str(), 1);
  const Outcome other = RunCli(nlopt_file.string() + " --quiet --no-plots -o " + (dir / "nlopt").string(), dir);
  ::unsetenv("HALFCAR_PLUGIN_DIR");
  EXPECT_EQ(other.exit_code, 0) << other.err;
}

// SLICOT is needed only where a fast Riccati or Lyapunov route fails, but a study needs it
// up front: otherwise its designs would fail one by one, and be stored as failed.
TEST(RunCommand, AStudyWithoutTheSlicotPluginIsAnInstallationErrorBeforeAnyFile) {
  const fs::path dir = testing::FreshDir("cli_slicot_plugin");
  const fs::path plugins = testing::PluginDirWithout(dir / "plugins", "halfcar_slicot.so", HALFCAR_BINARY);
  const nlohmann::json sweep = nlohmann::json::parse(R"({
    "kind": "sweep", "variables": [{"path": "/road/speed", "values": [10, 20]}]})");
  const fs::path file = testing::WriteJsonFile(dir, "sweep.json", testing::StudyWith(sweep, "sweep"));
  ::setenv("HALFCAR_PLUGIN_DIR", plugins.c_str(), 1);
  const Outcome missing = RunCli(file.string() + " --quiet -o " + (dir / "out").string(), dir);
  ::unsetenv("HALFCAR_PLUGIN_DIR");
  EXPECT_EQ(missing.exit_code, 4) << missing.err;
  EXPECT_EQ(missing.err, "halfcar run: installation error: the SLICOT plugin halfcar_slicot.so "
                         "is not installed (looked for " + (plugins / "halfcar_slicot.so").string() +
                             "); reinstall halfcar or set HALFCAR_PLUGIN_DIR to its directory\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

using Table = testing::CsvRows;

using testing::ReadCsv;

// The same table bit for bit, apart from how long each evaluation took and where its row came
// from: a design's result depends on nothing but the design (not on the process, the thread,
// the order of evaluation or whether it was computed before being stored).
void ExpectSameResults(const Table& a, const Table& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a[0], b[0]);
  const auto& header = a[0];
  for (size_t r = 1; r < a.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size()) << r;
    for (size_t k = 0; k < header.size(); ++k) {
      if (header[k] == "wall_time" || header[k] == "source") continue;
      EXPECT_EQ(a[r][k], b[r][k]) << "row " << r << " " << header[k];
    }
  }
}

TEST(RunCommand, AKilledRunResumesWithoutRepeatingStoredEvaluations) {
  const fs::path dir = testing::FreshDir("cli_resume");
  std::vector<double> speeds, distances;
  for (int i = 0; i < 40; ++i) speeds.push_back(5 + 0.5 * i);
  for (int i = 0; i < 50; ++i) distances.push_back(0.05 * i);
  const long total = static_cast<long>(speeds.size() * distances.size());
  nlohmann::json study = {
      {"kind", "sweep"},
      {"threads", 1},
      {"variables", {{{"path", "/road/speed"}, {"values", speeds}},
                     {{"path", "/control/preview_distance"}, {"values", distances}}}}};
  const fs::path file = testing::WriteJsonFile(dir, "long.json", testing::StudyWith(study, "long"));
  const fs::path out = dir / "killed";
  const fs::path store_file = out / "evaluations.sqlite";

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string study_arg = file.string(), out_arg = out.string();
    execl(HALFCAR_BINARY, HALFCAR_BINARY, "run", study_arg.c_str(), "-o", out_arg.c_str(),
          "--quiet", "--no-plots", static_cast<char*>(nullptr));
    _exit(127);
  }
  long stored = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!fs::exists(store_file)) continue;
    stored = EvaluationStore(store_file.string()).Count();
    if (stored >= total / 5) break;
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it was killed; make it longer";
  stored = EvaluationStore(store_file.string()).Count();
  ASSERT_GT(stored, 0);
  ASSERT_LT(stored, total);
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  const Outcome resumed = RunCli(file.string() + " --quiet --no-plots -o " + out.string(), dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const nlohmann::json summary = ReadJsonFile((out / "summary.json").string());
  EXPECT_EQ(summary["evaluations"]["requested"].get<long>(), total);
  EXPECT_EQ(summary["evaluations"]["computed"].get<long>(), total - stored);
  EXPECT_EQ(summary["evaluations"]["from_store"].get<long>(), stored);
  EXPECT_EQ(summary["evaluations"]["store"]["records_before"].get<long>(), stored);
  EXPECT_EQ(EvaluationStore(store_file.string()).Count(), total);

  const fs::path clean = dir / "uninterrupted";
  ASSERT_EQ(RunCli(file.string() + " --quiet --no-plots -o " + clean.string(), dir).exit_code, 0);
  const Table a = ReadCsv(out / "evaluations.csv"), b = ReadCsv(clean / "evaluations.csv");
  ASSERT_EQ(a.size(), static_cast<size_t>(total + 1));
  ExpectSameResults(a, b);
  // A second resume computes nothing and reproduces the table bit for bit (rows from the
  // store are returned exactly), apart from the source column.
  ASSERT_EQ(RunCli(file.string() + " --quiet --no-plots -o " + out.string(), dir).exit_code, 0);
  EXPECT_EQ(ReadJsonFile((out / "summary.json").string())["evaluations"]["computed"], 0);
  Table again = ReadCsv(out / "evaluations.csv");
  Table before = a;
  for (auto* t : {&again, &before}) {
    for (auto& row : *t) row.resize(row.size() - 1);
  }
  EXPECT_EQ(again, before);
}


// A small sweep (12 designs), written to `dir`.
fs::path SmallSweep(const fs::path& dir) {
  const nlohmann::json study = {
      {"kind", "sweep"},
      {"threads", 1},
      {"variables", {{{"path", "/road/speed"}, {"values", {10, 15, 20, 25}}},
                     {{"path", "/control/preview_distance"}, {"values", {0.0, 1.0, 2.0}}}}}};
  return testing::WriteJsonFile(dir, "small.json", testing::StudyWith(study, "small"));
}

TEST(RunCommand, ASecondRunOnTheSameDirectoryIsRefusedNamingTheHolder) {
  const fs::path dir = testing::FreshDir("cli_lock");
  const fs::path file = SmallSweep(dir), out = dir / "out";
  fs::create_directories(out);
  {
    const OutputDirectoryLock holder(out.string());  // as a running `halfcar run` holds it
    const Outcome refused = RunCli(file.string() + " --quiet --no-plots -o " + out.string(), dir);
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_EQ(refused.err.rfind("halfcar run: error: " + out.string() +
                                    ": in use by another halfcar run (pid " +
                                    std::to_string(::getpid()) + " on ",
                                0),
              0u)
        << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    EXPECT_FALSE(fs::exists(out / "evaluations.sqlite"));  // refused before touching the store
  }
  // Released (as at the holder's exit, even by kill -9): the run goes ahead.
  EXPECT_EQ(RunCli(file.string() + " --quiet --no-plots -o " + out.string(), dir).exit_code, 0);
}

TEST(RunCommand, ADamagedStoreIsSetAsideAndTheResultsAreThoseOfAFreshRun) {
  const fs::path dir = testing::FreshDir("cli_damaged");
  const fs::path file = SmallSweep(dir);
  const fs::path clean = dir / "clean", damaged = dir / "damaged";
  ASSERT_EQ(RunCli(file.string() + " --quiet --no-plots -o " + clean.string(), dir).exit_code, 0);
  // A store cut short (say, copied off a full disk) and one overwritten by something else.
  for (const bool truncate : {true, false}) {
    fs::remove_all(damaged);
    fs::create_directories(damaged);
    fs::copy_file(clean / "evaluations.sqlite", damaged / "evaluations.sqlite");
    if (truncate) {
      fs::resize_file(damaged / "evaluations.sqlite", fs::file_size(damaged / "evaluations.sqlite") / 3);
    } else {
      std::ofstream(damaged / "evaluations.sqlite", std::ios::binary) << std::string(9000, 'x');
    }
    const Outcome o = RunCli(file.string() + " --no-plots -o " + damaged.string(), dir);
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_NE(o.err.find("halfcar run: warning: evaluations.sqlite: the evaluation store was "
                         "damaged ("),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("set aside as evaluations.sqlite.damaged, its evaluations are recomputed"),
              std::string::npos)
        << o.err;
    EXPECT_TRUE(fs::exists(damaged / "evaluations.sqlite.damaged"));
    const nlohmann::json summary = ReadJsonFile((damaged / "summary.json").string());
    EXPECT_EQ(summary["evaluations"]["computed"], 12);
    ExpectSameResults(ReadCsv(clean / "evaluations.csv"), ReadCsv(damaged / "evaluations.csv"));
  }
}

// A small tmpfs as the output directory (root only; elsewhere the test says so and skips).
class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshDir("cli_full");
    mount_ = dir_ / "small";
    fs::create_directories(mount_);
    const std::string command = "mount -t tmpfs -o size=" + std::to_string(kBytes) + " tmpfs " +
                                mount_.string() + " 2>/dev/null";
    mounted_ = std::system(command.c_str()) == 0;
    if (!mounted_) HALFCAR_SKIP_TEST("cannot mount a tmpfs here (needs root): not tested");
  }
  void TearDown() override {
    if (mounted_) std::system(("umount " + mount_.string()).c_str());
  }
  static constexpr int kBytes = 48 * 1024;  // room for the lock and the store's first pages
  fs::path dir_, mount_;
  bool mounted_ = false;
};

TEST_F(FullDisk, AFullDiskIsOneMessageAndNoPartialOutputs) {
  const fs::path file = SmallSweep(dir_);
  const Outcome o = RunCli(file.string() + " --quiet --no-plots -o " + mount_.string(), dir_);
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  const bool says_why = o.err.find("No space left on device") != std::string::npos ||
                        o.err.find("database or disk is full") != std::string::npos;
  EXPECT_TRUE(says_why) << o.err;
  EXPECT_FALSE(fs::exists(mount_ / "summary.json"));
  for (const auto& entry : fs::directory_iterator(mount_)) {
    EXPECT_NE(entry.path().extension(), ".partial") << "left behind: " << entry.path();
  }
}

TEST_F(FullDisk, AReadOnlyDirectoryIsOneMessage) {
  ASSERT_EQ(std::system(("mount -o remount,ro " + mount_.string()).c_str()), 0);
  const fs::path file = SmallSweep(dir_);
  const Outcome o = RunCli(file.string() + " --quiet --no-plots -o " + mount_.string(), dir_);
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_NE(o.err.find("Read-only file system"), std::string::npos) << o.err;
}


// A design's result is a function of the design alone: the same sweep in another process, in
// the reverse order and on two threads instead of one gives every row bit for bit.
TEST(RunCommand, ResultsDoNotDependOnProcessOrderOrThreads) {
  const fs::path dir = testing::FreshDir("cli_determinism");
  const auto sweep = [&](const std::string& name, bool reversed, int threads) {
    std::vector<double> speeds = {10, 15, 20, 25}, distances = {0.0, 1.0, 2.0};
    if (reversed) {
      std::reverse(speeds.begin(), speeds.end());
      std::reverse(distances.begin(), distances.end());
    }
    const nlohmann::json study = {
        {"kind", "sweep"},
        {"threads", threads},
        {"variables", {{{"path", "/road/speed"}, {"values", speeds}},
                       {{"path", "/control/preview_distance"}, {"values", distances}}}}};
    const fs::path file = testing::WriteJsonFile(dir, name + ".json", testing::StudyWith(study, name));
    EXPECT_EQ(RunCli(file.string() + " --quiet --no-plots -o " + (dir / name).string(), dir).exit_code, 0);
    Table rows = ReadCsv(dir / name / "evaluations.csv");
    // Rows keyed by the variables (columns 1 and 2), without the evaluation number (column 0).
    for (auto& row : rows) row[0] = "";
    std::sort(rows.begin() + 1, rows.end());
    return rows;
  };
  ExpectSameResults(sweep("forward", false, 1), sweep("reversed", true, 2));
}

}  // namespace
}  // namespace halfcar
