// Monte Carlo verification and correction of study results (study.verify, docs/studies.md):
//   BM_VerifyIsoFront             the 20-point front of studies/iso_comfort_vs_road_holding.json
//                                 verified with the default Monte Carlo settings (20 x 100 s),
//                                 on the machine's threads; the time is the verification's own
//                                 (the search is served from a store made before the timing);
//   BM_SimulateOneFrontDesign     the reference: one of those simulations on one thread;
//   BM_CorrectStrongHysteresis    studies/strong_hysteresis_verified.json end to end (linear
//                                 optimum, the correction loop, the verification), fresh store.
#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "simulation/design_simulation.h"
#include "spec/design_spec.h"
#include "study/study_runner.h"

namespace {

namespace fs = std::filesystem;
using namespace halfcar;

fs::path ScratchDir(const std::string& name) {
  return fs::temp_directory_path() / ("halfcar_verify_bench_" + std::to_string(::getpid())) / name;
}

StudySpec IsoFront(bool verify) {
  nlohmann::json document =
      ReadJsonFile(std::string(HALFCAR_SOURCE_DIR) + "/studies/iso_comfort_vs_road_holding.json");
  if (verify) document["study"]["verify"] = nlohmann::json::object();
  return ParseStudySpec(document, std::string(HALFCAR_SOURCE_DIR) + "/studies");
}

RunOptions Quiet(const fs::path& dir) {
  RunOptions options;
  options.out_dir = dir.string();
  options.plots = false;
  options.report = false;
  options.progress = false;
  return options;
}

void BM_VerifyIsoFront(benchmark::State& state) {
  const fs::path searched = ScratchDir("searched"), verified = ScratchDir("verified");
  fs::remove_all(searched);
  RunStudy(IsoFront(false), Quiet(searched));
  const StudySpec spec = IsoFront(true);
  long designs = 0;
  for (auto _ : state) {
    fs::remove_all(verified);
    fs::create_directories(verified);
    fs::copy_file(searched / "evaluations.sqlite", verified / "evaluations.sqlite");
    const RunResult r = RunStudy(spec, Quiet(verified));
    const nlohmann::json& v = r.summary["verification"];
    designs = v["computed"].get<long>();
    state.SetIterationTime(v["wall_time"].get<double>());
  }
  state.counters["designs"] = static_cast<double>(designs);
  fs::remove_all(ScratchDir(""));
}
BENCHMARK(BM_VerifyIsoFront)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(3);

void BM_SimulateOneFrontDesign(benchmark::State& state) {
  const StudySpec spec = IsoFront(true);
  const DesignSpec design = ParseDesignSpec(spec.design, spec.base_dir);
  MonteCarloOptions options = spec.verify->monte_carlo;
  options.threads = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SimulateDesign(design.design, design.linearization, options).monte_carlo.wall_time);
  }
}
BENCHMARK(BM_SimulateOneFrontDesign)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_CorrectStrongHysteresis(benchmark::State& state) {
  const StudySpec spec =
      LoadStudySpec(std::string(HALFCAR_SOURCE_DIR) + "/studies/strong_hysteresis_verified.json");
  const fs::path dir = ScratchDir("corrected");
  long iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    state.ResumeTiming();
    const RunResult r = RunStudy(spec, Quiet(dir));
    iterations = r.summary["correction"]["runs"][0]["corrected_optimizations"].get<long>();
  }
  state.counters["corrected_optimizations"] = static_cast<double>(iterations);
  fs::remove_all(ScratchDir(""));
}
BENCHMARK(BM_CorrectStrongHysteresis)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
