// What rank 0 spends per design of a study run over many ranks (docs/parallel.md, scaling
// model): preparing the task (design document, store key, text), taking the outcome back
// (parsing the evaluate output, reading the metrics) and storing it (buffered into one
// transaction per group, against one transaction per record); next to the evaluation itself,
// which the other ranks do.
#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "spec/json_pointer.h"
#include "study/design_evaluator.h"
#include "study/evaluation_store.h"
#include "study/study_tasks.h"
#include "support/seed_vehicle.h"

namespace {

namespace fs = std::filesystem;
using namespace halfcar;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("halfcar_rank0_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// The seed design's evaluate output (as a worker sends it) and the metrics a study reads.
struct Typical {
  std::string output;
  std::vector<std::string> metrics;
  std::string key = CanonicalDesignText(testing::SeedSpec());  // a store key's size
  Typical() {
    const TaskFunction function = MakeStudyTaskFunction("", MonteCarloOptions{});
    output = function({study_task::kEvaluate, false, testing::SeedSpec().dump(), {}}, 1).output;
    metrics = NumericLeaves(nlohmann::json::parse(output), {"/spec", "/version"});
  }
};
const Typical& typical() {
  static const Typical t;
  return t;
}

// One evaluation: what a worker thread spends per design.
void BM_Evaluate(benchmark::State& state) {
  const TaskFunction function = MakeStudyTaskFunction("", MonteCarloOptions{});
  const Task task{study_task::kEvaluate, 1, testing::SeedSpec().dump(), {}};
  for (auto _ : state) benchmark::DoNotOptimize(function(task, 1));
}
BENCHMARK(BM_Evaluate)->Unit(benchmark::kMicrosecond);

// Rank 0 before dispatch: the design at the point's values, its store key, its task text.
void BM_PrepareTask(benchmark::State& state) {
  DesignEvaluator evaluator(testing::SeedSpec(), "", {"/road/speed", "/control/preview_distance"},
                            nullptr);
  double v = 0;
  for (auto _ : state) {
    const nlohmann::json design = evaluator.DesignAt({20.0, v += 1e-6});
    benchmark::DoNotOptimize(CanonicalDesignText(design));
    benchmark::DoNotOptimize(design.dump());
  }
}
BENCHMARK(BM_PrepareTask)->Unit(benchmark::kMicrosecond);

// Rank 0 after: the output text parsed, every metric read.
void BM_TakeOutcome(benchmark::State& state) {
  DesignEvaluator evaluator(testing::SeedSpec(), "", {}, nullptr);
  evaluator.SetMetrics(typical().metrics, {});
  for (auto _ : state) {
    DesignOutcome o;
    o.ok = true;
    o.output = nlohmann::json::parse(typical().output);
    benchmark::DoNotOptimize(evaluator.Metrics(o));
  }
  state.counters["output_bytes"] = static_cast<double>(typical().output.size());
  state.counters["metrics"] = static_cast<double>(typical().metrics.size());
}
BENCHMARK(BM_TakeOutcome)->Unit(benchmark::kMicrosecond);

// Storing: records buffered, one commit per `range(0)` records (1: a transaction each).
void BM_Store(benchmark::State& state) {
  const fs::path file = Scratch("store_" + std::to_string(state.range(0)) + ".sqlite");
  fs::remove(file);
  EvaluationStore store(file.string());
  const long group = state.range(0);
  long n = 0;
  for (auto _ : state) {
    store.Buffer(typical().key + std::to_string(n), {true, "", typical().output, 2.5e-4});
    if (++n % group == 0) store.Commit();
  }
  store.Commit();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Store)->Arg(1)->Arg(16)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
