// Study runs end to end (fresh store each time, no plots, no report): the default study's sweep
// (Figs. 2-8, 231 designs, 2 threads, and on one thread) and the shipped 30-point Pareto
// study.
#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "spec/json_reader.h"
#include "study/evaluation_store.h"
#include "study/study_runner.h"

namespace {

namespace fs = std::filesystem;
using namespace halfcar;

fs::path ScratchDir(const std::string& name) {
  return fs::temp_directory_path() / ("halfcar_study_bench_" + std::to_string(::getpid())) / name;
}

void RunFresh(benchmark::State& state, const std::string& study_file, bool without_monte_carlo,
              int threads = 0) {
  StudySpec spec = LoadStudySpec(std::string(HALFCAR_SOURCE_DIR) + "/studies/" + study_file);
  if (without_monte_carlo) spec.monte_carlo.reset();
  if (threads > 0) spec.threads = threads;
  RunOptions options;
  options.out_dir = ScratchDir(spec.name).string();
  options.plots = false;
  options.report = false;  // bench/report_bench measures the report
  options.progress = false;
  long evaluations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(options.out_dir);
    state.ResumeTiming();
    const RunResult r = RunStudy(spec, options);
    evaluations = r.computed;
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["us_per_design"] = benchmark::Counter(
      static_cast<double>(evaluations) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  fs::remove_all(options.out_dir);
}

void BM_SeedPaperSweep(benchmark::State& state) { RunFresh(state, "seed_paper.json", true); }
BENCHMARK(BM_SeedPaperSweep)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same sweep on one thread: its wall time per design against the solver's own
// (bench/evaluate_bench's BM_EvaluateStudyDesign, the same 231 designs).
void BM_SeedPaperSweepOneThread(benchmark::State& state) {
  RunFresh(state, "seed_paper.json", true, 1);
}
BENCHMARK(BM_SeedPaperSweepOneThread)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ComfortVsRoadHoldingPareto(benchmark::State& state) {
  RunFresh(state, "comfort_vs_road_holding.json", false);
}
BENCHMARK(BM_ComfortVsRoadHoldingPareto)->Unit(benchmark::kSecond)->Iterations(1);

// Resumed sweep: every design served from the store.
void BM_SeedPaperSweepFromStore(benchmark::State& state) {
  StudySpec spec = LoadStudySpec(std::string(HALFCAR_SOURCE_DIR) + "/studies/seed_paper.json");
  spec.monte_carlo.reset();
  RunOptions options;
  options.out_dir = ScratchDir("stored").string();
  options.plots = false;
  options.report = false;  // bench/report_bench measures the report
  options.progress = false;
  fs::remove_all(options.out_dir);
  RunStudy(spec, options);
  for (auto _ : state) benchmark::DoNotOptimize(RunStudy(spec, options).from_store);
  fs::remove_all(options.out_dir);
}
BENCHMARK(BM_SeedPaperSweepFromStore)->Unit(benchmark::kMillisecond);

}  // namespace

// studies/laden_unladen.json (Ipopt on exact gradients, 2 threads) with its 8 scenarios, with
// the first alone (unladen, 15 m/s, class B: the same machinery on one scenario), and as a
// plain study of that scenario's design (no scenarios). The target: 8 scenarios at
// most 8.5 times one scenario's wall time.
void BM_LadenUnladenOptimize(benchmark::State& state) {
  const std::string file = std::string(HALFCAR_SOURCE_DIR) + "/studies/laden_unladen.json";
  nlohmann::json doc = ReadJsonFile(file);
  nlohmann::json& study = doc["study"];
  const long scenarios = state.range(0);
  if (scenarios == 0) {
    doc.merge_patch(study["scenarios"][0]["patch"]);
    study.erase("scenarios");
    for (const char* list : {"objectives", "constraints"}) {
      for (auto& entry : study[list]) entry.erase("over");
    }
  } else {
    study["scenarios"].erase(study["scenarios"].begin() + scenarios, study["scenarios"].end());
  }
  StudySpec spec = ParseStudySpec(doc, fs::path(file).parent_path().string());
  spec.threads = 2;
  RunOptions options;
  options.out_dir = ScratchDir("laden_unladen_" + std::to_string(scenarios)).string();
  options.plots = false;
  options.report = false;
  options.progress = false;
  long rows = 0, computed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(options.out_dir);
    state.ResumeTiming();
    const RunResult r = RunStudy(spec, options);
    rows = r.evaluations;
    computed = r.computed;
  }
  state.counters["evaluations"] = static_cast<double>(rows);
  state.counters["designs"] = static_cast<double>(computed);
  fs::remove_all(options.out_dir);
}
BENCHMARK(BM_LadenUnladenOptimize)->Arg(0)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond)->MinTime(1.0);

BENCHMARK_MAIN();
