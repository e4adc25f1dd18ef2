// What rank 0 spends per design of a study run over many ranks (docs/parallel.md, scaling
// model): preparing the task (the design's values, its store key, the task's bytes), taking
// the outcome back (decoding the output values, reading the metrics) and storing it (buffered
// into one transaction per group, against one transaction per record); and all of it
// together, as DesignEvaluator::EvaluateBatch does it with an executor whose "ranks" answer at
// once with a real outcome. Next to the evaluation itself, which the other ranks do.
#include <unistd.h>

#include <cstring>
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

std::shared_ptr<const StudyDesigns> Designs() {
  static const auto designs = std::make_shared<const StudyDesigns>(
      testing::SeedSpec(), "", std::vector<std::string>{},
      std::vector<std::string>{"/road/speed", "/control/preview_distance"});
  return designs;
}

// The seed design's outcome (as a worker sends it) and every metric a study reads.
struct Typical {
  TaskOutcome outcome;
  std::vector<std::string> metrics;
  Typical() {
    const TaskFunction function = MakeStudyTaskFunction(Designs(), MonteCarloOptions{});
    outcome = function({study_task::kEvaluate, 1, EncodeDesignValues({{}, {20.0, 2.0}, {}, {}}), {}}, 1);
    DesignEvaluator evaluator(Designs(), nullptr);
    const DesignOutcome o = evaluator.EvaluateDesign({20.0, 2.0});
    for (const auto& e : o.layout->entries()) {
      const OutputKind kind = e.declaration().kind;
      if (kind == OutputKind::kNumber || kind == OutputKind::kCount) metrics.push_back(e.pointer);
    }
  }
};
const Typical& typical() {
  static const Typical t;
  return t;
}

// One evaluation: what a worker thread spends per design.
void BM_Evaluate(benchmark::State& state) {
  const TaskFunction function = MakeStudyTaskFunction(Designs(), MonteCarloOptions{});
  const Task task{study_task::kEvaluate, 1, EncodeDesignValues({{}, {20.0, 2.0}, {}, {}}), {}};
  for (auto _ : state) benchmark::DoNotOptimize(function(task, 1));
}
BENCHMARK(BM_Evaluate)->Unit(benchmark::kMicrosecond);

// An executor whose ranks answer every task at once with the typical outcome, delivering in
// groups of 64 (the MPI executor's batch).
class InstantExecutor final : public TaskExecutor {
 public:
  void Run(const std::vector<Task>& tasks, TaskSink& sink) override {
    for (size_t k = 0; k < tasks.size(); ++k) {
      sink.Deliver(k, typical().outcome);
      if (k % 64 == 63) sink.Flush();
    }
    sink.Flush();
  }
  int ranks() const override { return 64; }
  int threads_per_rank() const override { return 1; }
};

// Rank 0's whole cost per design of a sweep batch of 256 new designs: values, keys, the store
// lookup, tasks, the outcome taken back and stored (a transaction per batch), the row
// recorded with its metrics, and the rows handed on (TakeRecords).
void BM_Rank0PerDesign(benchmark::State& state) {
  const fs::path file = Scratch("rank0.sqlite");
  fs::remove(file);
  EvaluationStore store(file.string());
  DesignEvaluator evaluator(Designs(), &store);
  InstantExecutor executor;
  evaluator.SetExecutor(&executor);
  evaluator.SetMetrics(typical().metrics, {});
  double v = 0;
  constexpr int kBatch = 256;
  for (auto _ : state) {
    std::vector<std::vector<double>> points(kBatch);
    for (auto& p : points) p = {20.0, v += 1e-6};
    benchmark::DoNotOptimize(evaluator.EvaluateBatch(points, 1));
    benchmark::DoNotOptimize(evaluator.TakeRecords());
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.counters["us_per_design"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kBatch), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["metrics"] = static_cast<double>(typical().metrics.size());
}
BENCHMARK(BM_Rank0PerDesign)->Unit(benchmark::kMillisecond);

// Rank 0 before dispatch: the design's values, its store key, its task's bytes.
void BM_PrepareTask(benchmark::State& state) {
  double v = 0;
  for (auto _ : state) {
    const DesignValues d{{}, {20.0, v += 1e-6}, {}, {}};
    benchmark::DoNotOptimize(EncodeDesignValues(d));
  }
}
BENCHMARK(BM_PrepareTask)->Unit(benchmark::kMicrosecond);

// Rank 0 after: the outcome's bytes decoded.
void BM_TakeOutcome(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(DecodeEvaluationValues(typical().outcome.output));
  state.counters["output_bytes"] = static_cast<double>(typical().outcome.output.size());
}
BENCHMARK(BM_TakeOutcome)->Unit(benchmark::kMicrosecond);

// Storing: records buffered, one commit per `range(0)` records (1: a transaction each).
void BM_Store(benchmark::State& state) {
  const fs::path file = Scratch("store_" + std::to_string(state.range(0)) + ".sqlite");
  fs::remove(file);
  EvaluationStore store(file.string());
  const long group = state.range(0);
  long n = 0;
  std::string key(40, '\0');
  for (auto _ : state) {
    std::memcpy(key.data(), &n, sizeof n);
    store.Buffer(key, {true, "", typical().outcome.output, 2.5e-4});
    if (++n % group == 0) store.Commit();
  }
  store.Commit();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Store)->Arg(1)->Arg(16)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
