// `mpirun -n N halfcar run|simulate` end to end: the same outputs as one process for every N,
// resuming after a dead rank or a killed job, errors reported once.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli/cli_runner.h"
#include "spec/json_reader.h"
#include "study/evaluation_store.h"
#include "support/plugin_dir.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::ReadCsv;

// Open MPI refuses root without these; tests run as root in containers.
struct AllowRoot {
  AllowRoot() {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
} allow_root;

std::string Mpirun(int ranks) {
  return std::string(HALFCAR_MPIEXEC) + " -n " + std::to_string(ranks) + " " +
         HALFCAR_MPIEXEC_FLAGS + " " + HALFCAR_BINARY;
}

CliResult Shell(const std::string& command) {
  const fs::path dir = fs::temp_directory_path() / "halfcar_cli_test";
  fs::create_directories(dir);
  const std::string tag = testing::UniqueTag();
  const std::string out = (dir / ("mpi_out_" + tag)).string(), err = (dir / ("mpi_err_" + tag)).string();
  const int status = std::system((command + " >" + out + " 2>" + err + " </dev/null").c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = testing::ReadWholeFile(out);
  r.err = testing::ReadWholeFile(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// halfcar run on one process (no mpirun) or on `ranks` ranks, 1 thread each.
CliResult RunStudy(const fs::path& study, const fs::path& out, int ranks, bool plots = false) {
  const std::string args = " run " + study.string() + " -o " + out.string() + " --quiet" +
                           (plots ? "" : " --no-plots");
  if (ranks == 0) return Shell(std::string(HALFCAR_BINARY) + args);
  return Shell(Mpirun(ranks) + args + " --threads-per-rank 1");
}

// scripts/compare_results.py: every CSV and JSON file alike, wall times and the record of
// ranks and threads aside.
void ExpectSameResults(const fs::path& expected, const fs::path& actual) {
  const CliResult r = Shell("python3 " + testing::SourceDir() + "/scripts/compare_results.py " +
                          expected.string() + " " + actual.string());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}


nlohmann::json Summary(const fs::path& out) { return ReadJsonFile((out / "summary.json").string()); }

TEST(MpiRun, SweepWithFailuresAndRepeatsIsTheSameOnEveryRankCount) {
  const fs::path dir = testing::FreshDir("mpi_sweep");
  // Two iterations do not converge the linearization (failed evaluations); 30 is listed
  // twice (repeated designs).
  const nlohmann::json study = {
      {"kind", "sweep"},
      {"variables", {{{"path", "/road/speed"}, {"values", {10, 15, 20, 25, 30}}},
                     {{"path", "/linearization/max_iterations"}, {"values", {50, 2, 30, 30}}},
                     {{"path", "/control/preview_distance"}, {"values", {0.5, 2}}}}},
      {"objectives", {{{"metric", "/rms/body/heave_acceleration"}}}},
      {"figures", {{{"name", "heave"}, {"x", "/road/speed"}, {"series", "/control/preview_distance"},
                    {"y", "/rms/body/heave_acceleration"}}}}};
  nlohmann::json doc = testing::StudyWith(study, "sweep");
  doc["linearization"] = {{"max_iterations", 50}};
  const fs::path file = testing::WriteJsonFile(dir, "sweep.json", doc);
  ASSERT_EQ(RunStudy(file, dir / "one", 0).exit_code, 0);
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(ranks);
    const fs::path out = dir / ("ranks" + std::to_string(ranks));
    const CliResult r = RunStudy(file, out, ranks);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameResults(dir / "one", out);
    const nlohmann::json summary = Summary(out);
    EXPECT_EQ(summary["parallel"], nlohmann::json({{"ranks", ranks}, {"threads_per_rank", 1}}));
    EXPECT_EQ(summary["evaluations"]["requested"], 40);
    EXPECT_EQ(summary["evaluations"]["failed"], 10);
    EXPECT_EQ(summary["evaluations"]["repeated"], 10);
    // One record per design, whichever rank computed it.
    EXPECT_EQ(summary["evaluations"]["computed"], 30);
    EXPECT_EQ(EvaluationStore((out / "evaluations.sqlite").string()).Count(), 30);
    const auto rows = ReadCsv(out / "evaluations.csv");
    ASSERT_EQ(rows.size(), 41u);
    const size_t reason = static_cast<size_t>(
        std::find(rows[0].begin(), rows[0].end(), "reason") - rows[0].begin());
    EXPECT_NE(rows[3][reason].find("statistical linearization did not converge"), std::string::npos)
        << rows[3][reason];
  }
}

TEST(MpiRun, ParetoFrontsAreTheSameOnEveryRankCount) {
  const fs::path dir = testing::FreshDir("mpi_pareto");
  nlohmann::json study = nlohmann::json::parse(R"({
    "kind": "pareto",
    "variables": [
      {"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e4, "initial": 10, "scale": "log"},
      {"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
    "optimizer": {"library": "ipopt", "relative_tolerance": 1e-5, "max_evaluations": 300},
    "pareto": {"method": "epsilon_constraint", "points": 7}})");
  const fs::path epsilon = testing::WriteJsonFile(dir, "epsilon.json", testing::StudyWith(study, "epsilon"));
  study["pareto"] = {{"method", "nsga2"}, {"points", 8}, {"generations", 4}, {"seed", 3}};
  const fs::path nsga2 = testing::WriteJsonFile(dir, "nsga2.json", testing::StudyWith(study, "nsga2"));
  for (const fs::path& file : {epsilon, nsga2}) {
    SCOPED_TRACE(file.string());
    const fs::path one = dir / (file.stem().string() + "_one");
    ASSERT_EQ(RunStudy(file, one, 0).exit_code, 0);
    EXPECT_GE(Summary(one)["pareto"]["front_size"].get<int>(), 2);
    for (int ranks : {2, 3}) {
      const fs::path out = dir / (file.stem().string() + std::to_string(ranks));
      const CliResult r = RunStudy(file, out, ranks);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      ExpectSameResults(one, out);
      EXPECT_EQ(EvaluationStore((out / "evaluations.sqlite").string()).Count(),
                Summary(out)["evaluations"]["computed"].get<long>());
    }
  }
}

// Exact gradients (each design with its derivatives is one task) and finite differences (a
// gradient is a batch of 2 n designs).
TEST(MpiRun, OptimizationPerValueIsTheSameOnTwoRanks) {
  const fs::path dir = testing::FreshDir("mpi_optimize");
  nlohmann::json study = nlohmann::json::parse(R"({
    "kind": "optimize",
    "for_each": {"path": "/road/speed", "values": [10, 25]},
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 6, "initial": 1},
                  {"path": "/control/weights/front/tyre_deflection", "lower": 0.1, "upper": 1e4, "initial": 10, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/tyre_deflection", "max": 0.004}],
    "optimizer": {"library": "ipopt", "max_evaluations": 150}})");
  for (const std::string gradient : {"exact", "finite_difference"}) {
    SCOPED_TRACE(gradient);
    study["optimizer"]["gradient"] = gradient;
    const fs::path file = testing::WriteJsonFile(dir, gradient + ".json", testing::StudyWith(study, "optimize"));
    const fs::path one = dir / (gradient + "_one"), two = dir / (gradient + "_two");
    ASSERT_EQ(RunStudy(file, one, 0).exit_code, 0);
    const CliResult r = RunStudy(file, two, 2);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameResults(one, two);
    EXPECT_EQ(EvaluationStore((two / "evaluations.sqlite").string()).Count(),
              Summary(two)["evaluations"]["computed"].get<long>());
  }
}

TEST(MpiRun, MonteCarloFiguresAreTheSameOnEveryRankCount) {
  const fs::path dir = testing::FreshDir("mpi_monte_carlo");
  nlohmann::json doc = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "sweep",
    "variables": [{"path": "/control/preview_distance", "values": [0, 2]}],
    "monte_carlo": {"x": "/road/speed", "x_values": [10, 25], "series": "/control/preview_distance",
                    "series_values": [0, 2], "psd_figure": "road_psd",
                    "figures": [{"name": "stroke_mc", "y": "/rms/front/suspension_stroke"}]}})"),
                                          "mc");
  doc["monte_carlo"] = {{"realizations", 3}, {"duration", 4}, {"transient", 1}, {"seed", 5}};
  const fs::path file = testing::WriteJsonFile(dir, "mc.json", doc);
  ASSERT_EQ(RunStudy(file, dir / "one", 0).exit_code, 0);
  for (int ranks : {2, 3}) {
    const fs::path out = dir / ("ranks" + std::to_string(ranks));
    const CliResult r = RunStudy(file, out, ranks);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameResults(dir / "one", out);
    EXPECT_EQ(Summary(out)["monte_carlo"]["computed"], 4);
  }
}

// study.verify: the simulations of the reported designs are tasks over the ranks, and the
// correction's loop runs its optimizations and simulations there too.
TEST(MpiRun, VerificationAndCorrectionAreTheSameOnEveryRankCount) {
  const fs::path dir = testing::FreshDir("mpi_verify");
  const nlohmann::json mc = {{"realizations", 3}, {"duration", 6}, {"transient", 1}, {"seed", 9}};
  nlohmann::json front = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "pareto",
    "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e4, "initial": 10, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
    "optimizer": {"library": "ipopt", "relative_tolerance": 1e-5, "max_evaluations": 200},
    "pareto": {"method": "epsilon_constraint", "points": 4}})"), "front");
  front["study"]["verify"] = {{"monte_carlo", mc}};
  nlohmann::json corrected = testing::StudyWith(nlohmann::json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e4, "initial": 10, "scale": "log"}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "constraints": [{"metric": "/rms/front/tyre_deflection", "max": 0.003}],
    "optimizer": {"library": "ipopt", "max_evaluations": 200}})"), "corrected");
  corrected["study"]["verify"] = {{"monte_carlo", mc}, {"correct", true}};
  for (const auto& [name, doc] : {std::pair{"front", front}, std::pair{"corrected", corrected}}) {
    SCOPED_TRACE(name);
    const fs::path file = testing::WriteJsonFile(dir, std::string(name) + ".json", doc);
    const fs::path one = dir / (std::string(name) + "_one");
    ASSERT_EQ(RunStudy(file, one, 0).exit_code, 0);
    EXPECT_TRUE(fs::exists(one / "verification.csv"));
    for (int ranks : {2, 3}) {
      const fs::path out = dir / (std::string(name) + std::to_string(ranks));
      const CliResult r = RunStudy(file, out, ranks);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      ExpectSameResults(one, out);
    }
  }
}

TEST(MpiSimulate, RealizationsOverRanksGiveTheSameNumbers) {
  const fs::path dir = testing::FreshDir("mpi_simulate");
  nlohmann::json spec = testing::SeedSpec();
  spec["monte_carlo"] = {{"realizations", 7}, {"duration", 4}, {"transient", 1}, {"seed", 11}};
  const fs::path file = testing::WriteJsonFile(dir, "spec.json", spec);
  auto simulate = [&](const std::string& launcher, const std::string& name) {
    fs::create_directories(dir / name);
    return Shell(launcher + " simulate " + file.string() + " --quiet --threads-per-rank 1 -o " +
               (dir / name / "out.json").string() + " --histories " + (dir / name / "h").string());
  };
  ASSERT_EQ(simulate(HALFCAR_BINARY, "one").exit_code, 0);
  for (int ranks : {2, 3}) {
    const std::string name = "ranks" + std::to_string(ranks);
    const CliResult r = simulate(Mpirun(ranks), name);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameResults(dir / "one", dir / name);
    const nlohmann::json out = ReadJsonFile((dir / name / "out.json").string());
    EXPECT_EQ(out["parallel"], nlohmann::json({{"ranks", ranks}, {"threads_per_rank", 1}}));
  }
}

// The lines of `err` that halfcar wrote (mpirun adds its own).
std::vector<std::string> HalfcarLines(const std::string& err) {
  std::istringstream lines(err);
  std::vector<std::string> ours;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("halfcar", 0) == 0) ours.push_back(line);
  }
  return ours;
}

TEST(MpiRun, BadInputIsReportedOnceWithExitTwo) {
  const fs::path dir = testing::FreshDir("mpi_bad");
  const nlohmann::json study = {
      {"kind", "sweep"},
      {"variables", {{{"path", "/control/nothing/here"}, {"values", {1, 2}}}}}};
  const fs::path file = testing::WriteJsonFile(dir, "bad.json", testing::StudyWith(study, "bad"));
  const CliResult r = RunStudy(file, dir / "out", 3);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // mpirun adds lines of its own; halfcar says it once.
  const std::vector<std::string> ours = HalfcarLines(r.err);
  ASSERT_EQ(ours.size(), 1u) << r.err;
  EXPECT_EQ(ours[0].rfind("halfcar run: error: /study/variables/0/path: ", 0), 0u) << ours[0];
  const CliResult option = Shell(Mpirun(2) + " run " + file.string() + " --threads-per-rank 0");
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_EQ(option.err.rfind("halfcar: error: --threads", 0), 0u) << option.err;
}

// MPI is a plugin (halfcar_mpi.so), loaded only by a process an MPI launcher started: one
// without it under mpirun is an installation error, exit 4, said once (by rank 0), before
// any file; the same binary without mpirun needs no plugin at all.
TEST(MpiRun, WithoutTheMpiPluginIsAnInstallationErrorSaidOnce) {
  const fs::path dir = testing::FreshDir("mpi_no_plugin");
  const fs::path empty = testing::PluginDirWithout(dir / "no_plugins", "halfcar_mpi.so", HALFCAR_BINARY);
  const nlohmann::json study = {
      {"kind", "sweep"},
      {"variables", {{{"path", "/road/speed"}, {"values", {10, 20}}}}}};
  const fs::path file = testing::WriteJsonFile(dir, "sweep.json", testing::StudyWith(study, "sweep"));
  // Each rank runs `env` with the variable, then halfcar: no launcher-specific option.
  const std::string env = "env HALFCAR_PLUGIN_DIR=" + empty.string() + " ";
  const CliResult r = Shell(std::string(HALFCAR_MPIEXEC) + " -n 2 " + HALFCAR_MPIEXEC_FLAGS + " " +
                            env + HALFCAR_BINARY + " run " + file.string() + " --quiet -o " +
                            (dir / "out").string());
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const std::vector<std::string> ours = HalfcarLines(r.err);
  ASSERT_EQ(ours.size(), 1u) << r.err;
  EXPECT_EQ(ours[0], "halfcar: installation error: the MPI plugin halfcar_mpi.so is not "
                     "installed (looked for " + (empty / "halfcar_mpi.so").string() +
                         "); reinstall halfcar or set HALFCAR_PLUGIN_DIR to its directory");
  EXPECT_FALSE(fs::exists(dir / "out"));
  const CliResult alone = Shell(env + HALFCAR_BINARY + " run " + file.string() +
                                " --quiet --no-plots -o " + (dir / "alone").string());
  EXPECT_EQ(alone.exit_code, 0) << alone.err;
}

// Whether `pid` is a process that has not ended (a zombie has).
bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string id, comm, state;
  return stat >> id >> comm >> state && state != "Z";
}

// The ranks mpirun started (its children).
std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    long ppid = 0;
    if (stat >> pid >> comm >> state >> ppid && ppid == parent) children.push_back(std::stoi(pid));
  }
  return children;
}

// Starts `ranks` ranks on the study; once the store holds `fraction` of `total` records,
// kills it as `kill_job` says and waits until every rank is gone. Returns the records stored.
long KilledRun(const fs::path& study, const fs::path& out, int ranks, long total, double fraction,
               const std::function<void(pid_t mpirun, const std::vector<pid_t>& ranks)>& kill_job) {
  const pid_t mpirun = fork();
  if (mpirun == 0) {
    const std::string command = Mpirun(ranks) + " run " + study.string() + " -o " + out.string() +
                                " --quiet --no-plots --threads-per-rank 1 >/dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path store_file = out / "evaluations.sqlite";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  long stored = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!fs::exists(store_file)) continue;
    stored = EvaluationStore(store_file.string()).Count();
    if (stored >= fraction * total) break;
  }
  const std::vector<pid_t> children = ChildrenOf(mpirun);
  kill_job(mpirun, children);
  int status = 0;
  waitpid(mpirun, &status, 0);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the run finished before it was killed; make it longer";
  for (pid_t rank : children) {
    while (Alive(rank) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_FALSE(Alive(rank)) << "rank process " << rank << " outlived its job";
  }
  return EvaluationStore(store_file.string()).Count();
}

TEST(MpiRun, AKilledJobResumesOnAnyRankCountWithoutRepeatingStoredEvaluations) {
  const fs::path dir = testing::FreshDir("mpi_resume");
  std::vector<double> speeds, distances;
  for (int i = 0; i < 40; ++i) speeds.push_back(5 + 0.6 * i);
  for (int i = 0; i < 30; ++i) distances.push_back(0.1 * i);
  const long total = static_cast<long>(speeds.size() * distances.size());
  const nlohmann::json study = {
      {"kind", "sweep"},
      {"variables", {{{"path", "/road/speed"}, {"values", speeds}},
                     {{"path", "/control/preview_distance"}, {"values", distances}}}}};
  // A slow fixed-point scheme (several ms a design): the job is still far from done when
  // mpirun has passed the kill on, however loaded the machine.
  nlohmann::json doc = testing::StudyWith(study, "long");
  doc["linearization"] = {{"method", "damped"}, {"damping", 0.1}, {"tolerance", 1e-13},
                          {"max_iterations", 100000}};
  const fs::path file = testing::WriteJsonFile(dir, "long.json", doc);
  const fs::path out = dir / "killed";

  // A rank dies (kill -9 on a worker): the job ends, what was stored stays.
  const long first = KilledRun(file, out, 2, total, 0.3, [](pid_t, const std::vector<pid_t>& ranks) {
    ASSERT_GE(ranks.size(), 2u);
    kill(ranks.back(), SIGKILL);
  });
  ASSERT_GE(first, 0.3 * total);
  ASSERT_LT(first, total);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // The whole job killed (SIGTERM to mpirun, as a batch system does) during the resume on 3.
  // Killed as soon as it has added to the store (mpirun takes a while to pass SIGTERM on).
  const double fraction = static_cast<double>(first) / static_cast<double>(total) + 0.02;
  const long second = KilledRun(file, out, 3, total, fraction, [](pid_t mpirun, const std::vector<pid_t>&) {
    kill(mpirun, SIGTERM);
  });
  ASSERT_GT(second, first);
  ASSERT_LT(second, total);

  // Resumed on one process, then rerun on 2 ranks: only what is missing is computed.
  ASSERT_EQ(RunStudy(file, out, 0).exit_code, 0);
  nlohmann::json summary = Summary(out);
  EXPECT_EQ(summary["evaluations"]["requested"].get<long>(), total);
  EXPECT_EQ(summary["evaluations"]["computed"].get<long>(), total - second);
  EXPECT_EQ(summary["evaluations"]["from_store"].get<long>(), second);
  EXPECT_EQ(summary["evaluations"]["store"]["records_before"].get<long>(), second);
  EXPECT_EQ(EvaluationStore((out / "evaluations.sqlite").string()).Count(), total);
  ASSERT_EQ(RunStudy(file, out, 2).exit_code, 0);
  EXPECT_EQ(Summary(out)["evaluations"]["computed"], 0);
  std::cout << "sweep of " << total << ": " << first << " stored when a rank was killed, "
            << second << " when the resume was killed, "
            << summary["evaluations"]["computed"].get<long>() << " computed by the last resume\n";

  // Every row as an uninterrupted run has it, bit for bit (source and wall time aside).
  ASSERT_EQ(RunStudy(file, dir / "clean", 2).exit_code, 0);
  auto strip = [](testing::CsvRows rows) {
    const size_t wall = static_cast<size_t>(
        std::find(rows[0].begin(), rows[0].end(), "wall_time") - rows[0].begin());
    for (auto& row : rows) {
      row.resize(row.size() - 1);  // source
      row.erase(row.begin() + static_cast<long>(wall));
    }
    return rows;
  };
  const auto resumed = strip(ReadCsv(out / "evaluations.csv"));
  ASSERT_EQ(resumed.size(), static_cast<size_t>(total + 1));
  EXPECT_EQ(resumed, strip(ReadCsv(dir / "clean" / "evaluations.csv")));
}

TEST(MpiRun, ShippedStudiesGiveTheCommittedResults) {
  const fs::path dir = testing::FreshDir("mpi_shipped");
  const std::vector<std::pair<std::string, int>> studies = {
      {"comfort_vs_road_holding", 3}, {"preview_per_speed", 2}, {"seed_paper", 2},
      {"iso_comfort_vs_road_holding", 2}, {"strong_hysteresis_verified", 2},
      {"laden_unladen", 2}};
  for (const auto& [name, ranks] : studies) {
    SCOPED_TRACE(name);
    const fs::path out = dir / name;
    const CliResult r = RunStudy(testing::StudiesDir() + "/" + name + ".json", out, ranks, true);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameResults(testing::SourceDir() + "/results/" + name, out);
  }
}

}  // namespace
}  // namespace halfcar
