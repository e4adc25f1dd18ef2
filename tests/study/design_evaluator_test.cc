#include "study/design_evaluator.h"

#include <atomic>
#include <cmath>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "base/parallel_for.h"
#include "report/evaluation_report.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "study/study_tasks.h"
#include "study/sweep.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

// Linear springs (alpha = 1), passive, I = M a b: the half car splits into two quarter cars
// with closed-form rms (docs/method.md §6).
nlohmann::json QuarterCarDesign() {
  nlohmann::json d = testing::SeedSpec();
  d["vehicle"]["front"]["alpha"] = 1.0;
  d["vehicle"]["rear"]["alpha"] = 1.0;
  const double M = d["vehicle"]["sprung_mass"], a = d["vehicle"]["front"]["cg_distance"],
               b = d["vehicle"]["rear"]["cg_distance"];
  d["vehicle"]["pitch_inertia"] = M * a * b;
  d["control"] = {{"law", "passive"}};
  return d;
}

double QuarterCarStrokeRms(const nlohmann::json& d, double damping) {
  const double M = d["vehicle"]["sprung_mass"], a = d["vehicle"]["front"]["cg_distance"],
               b = d["vehicle"]["rear"]["cg_distance"], mu = d["vehicle"]["front"]["unsprung_mass"];
  const double c = d["road"]["roughness"], V = d["road"]["speed"];
  const double ms = M * b / (a + b), q = 2 * std::numbers::pi * c * V;
  return std::sqrt(q * (ms + mu) / (2 * damping));
}

TEST(DesignEvaluator, MetricsMatchTheQuarterCarClosedForm) {
  const nlohmann::json design = QuarterCarDesign();
  DesignEvaluator evaluator(design, "", {"/vehicle/front/damping"}, nullptr);
  evaluator.SetMetrics({"/rms/front/suspension_stroke", "/rms/body/heave_acceleration"}, {});
  for (double damping : {800.0, 1290.0, 2500.0}) {
    const auto e = evaluator.Evaluate({damping});
    ASSERT_TRUE(e.ok) << e.reason;
    EXPECT_NEAR(e.metrics[0], QuarterCarStrokeRms(design, damping), 1e-9 * e.metrics[0]) << damping;
  }
  EXPECT_EQ(evaluator.computed(), 3);
  EXPECT_EQ(evaluator.records().size(), 3u);
}

TEST(DesignEvaluator, SameAsEvaluatingTheEditedSpecDirectly) {
  nlohmann::json design = testing::SeedSpec();
  DesignEvaluator evaluator(design, "", {"/control/preview_distance", "/road/speed"}, nullptr);
  evaluator.SetMetrics({"/rms/front/tyre_deflection", "/performance_index"}, {"/performance_index"});
  const auto e = evaluator.Evaluate({1.5, 25.0});
  ASSERT_TRUE(e.ok);
  design["control"]["preview_distance"] = 1.5;
  design["road"]["speed"] = 25.0;
  const Design d = ParseDesignSpec(design, "").design;
  const auto direct = SolveEquivalentLinearization(d);
  EXPECT_EQ(e.metrics[0], direct.response.front.tyre_deflection);
  EXPECT_EQ(e.metrics[1], direct.response.performance_index);
}

TEST(DesignEvaluator, FailuresAreOutcomesWithTheirReason) {
  nlohmann::json design = testing::SeedSpec();
  DesignEvaluator evaluator(design, "", {"/vehicle/front/damping"}, nullptr);
  evaluator.SetMetrics({"/rms/front/tyre_deflection"}, {"/rms/front/tyre_deflection"});
  const auto invalid = evaluator.Evaluate({-5.0});
  EXPECT_FALSE(invalid.ok);
  EXPECT_NE(invalid.reason.find("/vehicle/front/damping: -5"), std::string::npos) << invalid.reason;
  EXPECT_TRUE(std::isnan(invalid.metrics[0]));

  design["linearization"] = {{"max_iterations", 1}};
  DesignEvaluator stuck(design, "", {"/vehicle/front/damping"}, nullptr);
  stuck.SetMetrics({"/rms/front/tyre_deflection"}, {});
  const auto unconverged = stuck.Evaluate({1290.0});
  EXPECT_FALSE(unconverged.ok);
  EXPECT_FALSE(unconverged.reason.empty());
  EXPECT_EQ(stuck.failed(), 1);

  // A required metric the design does not produce (passive law: no performance index).
  nlohmann::json passive = testing::SeedSpec();
  passive["control"] = {{"law", "passive"}};
  DesignEvaluator no_index(passive, "", {"/vehicle/front/damping"}, nullptr);
  no_index.SetMetrics({"/performance_index"}, {"/performance_index"});
  const auto missing = no_index.Evaluate({1290.0});
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.reason.find("/performance_index"), std::string::npos);
}

// Within a batch the store commits now and then; when the batch ends, everything it computed
// is committed: another connection (a later run, a reader) sees every design.
TEST(DesignEvaluator, ABatchsDesignsAreCommittedWhenItEnds) {
  const auto dir = testing::FreshDir("evaluator_commit");
  const std::string file = (dir / "e.sqlite").string();
  EvaluationStore store(file);
  DesignEvaluator evaluator(testing::SeedSpec(), "", {"/control/preview_distance"}, &store);
  evaluator.SetMetrics({"/rms/front/tyre_deflection"}, {});
  evaluator.EvaluateBatch({{0.1}, {0.2}, {0.3}, {-1.0}, {0.2}}, 2);
  EvaluationStore reader(file);
  EXPECT_EQ(reader.Count(), 4);  // the failed design too; the repeat once
}

TEST(DesignEvaluator, StoreServesRepeatsBitForBit) {
  const auto dir = testing::FreshDir("evaluator_store");
  EvaluationStore store((dir / "e.sqlite").string());
  DesignEvaluator evaluator(testing::SeedSpec(), "", {"/control/preview_distance"}, &store);
  evaluator.SetMetrics({"/rms/front/tyre_deflection", "/rms/rear/control_force"}, {});
  const auto first = evaluator.Evaluate({0.75});
  const auto again = evaluator.Evaluate({0.75});
  const auto failed = evaluator.Evaluate({-1.0});
  const auto failed_again = evaluator.Evaluate({-1.0});
  EXPECT_EQ(evaluator.computed(), 2);
  EXPECT_EQ(evaluator.repeated(), 2);
  EXPECT_EQ(evaluator.from_store(), 0);
  EXPECT_EQ(store.Count(), 2);
  EXPECT_EQ(first.metrics[0], again.metrics[0]);
  EXPECT_EQ(first.metrics[1], again.metrics[1]);
  EXPECT_FALSE(failed_again.ok);
  EXPECT_EQ(failed.reason, failed_again.reason);
  const auto records = evaluator.records();
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0].source, EvaluationSource::kComputed);
  EXPECT_EQ(records[1].source, EvaluationSource::kRepeat);
  // A second evaluator (a later run) finds the records of the first.
  DesignEvaluator later(testing::SeedSpec(), "", {"/control/preview_distance"}, &store);
  later.SetMetrics({"/rms/front/tyre_deflection", "/rms/rear/control_force"}, {});
  const auto stored = later.Evaluate({0.75});
  EXPECT_EQ(later.computed(), 0);
  EXPECT_EQ(later.from_store(), 1);
  EXPECT_EQ(stored.metrics, first.metrics);
}

// Rows taken batch by batch are the rows of all batches at once: the same order numbers and
// sources (a design of an earlier, taken batch is a repeat), and the counts include them.
TEST(DesignEvaluator, TakenRowsAreThoseOfAllRowsAtOnce) {
  const std::vector<std::vector<double>> first{{0.25}, {0.5}, {0.25}}, second{{0.5}, {-1.0}, {1.0}};
  const auto dir = testing::FreshDir("evaluator_take");
  // Each its own store, which an earlier run left with the design at 1.0.
  std::vector<std::unique_ptr<EvaluationStore>> stores;
  auto evaluator = [&] {
    stores.push_back(std::make_unique<EvaluationStore>(
        (dir / (std::to_string(stores.size()) + ".sqlite")).string()));
    auto make = [&] {
      auto e = std::make_unique<DesignEvaluator>(
          testing::SeedSpec(), "", std::vector<std::string>{"/control/preview_distance"},
          stores.back().get());
      e->SetMetrics({"/rms/front/tyre_deflection"}, {});
      return e;
    };
    make()->Evaluate({1.0});
    return make();
  };
  auto whole = evaluator();
  whole->EvaluateBatch(first, 2, 0);
  whole->EvaluateBatch(second, 2, 3);
  const auto all = whole->records();

  auto parts = evaluator();
  parts->EvaluateBatch(first, 2, 0);
  auto taken = parts->TakeRecords();
  EXPECT_TRUE(parts->records().empty());
  EXPECT_EQ(parts->rows(), 3);
  parts->EvaluateBatch(second, 2, 3);
  EXPECT_EQ(parts->records().size(), 3u);
  const auto rest = parts->TakeRecords();
  taken.insert(taken.end(), rest.begin(), rest.end());
  EXPECT_TRUE(parts->TakeRecords().empty());

  ASSERT_EQ(all.size(), 6u);
  ASSERT_EQ(taken.size(), all.size());
  const std::vector<EvaluationSource> sources{EvaluationSource::kComputed, EvaluationSource::kComputed,
                                              EvaluationSource::kRepeat,   EvaluationSource::kRepeat,
                                              EvaluationSource::kComputed, EvaluationSource::kStore};
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(taken[i].order, static_cast<long>(i));
    EXPECT_EQ(taken[i].order, all[i].order);
    EXPECT_EQ(taken[i].values, all[i].values);
    EXPECT_EQ(taken[i].source, sources[i]) << i;
    EXPECT_EQ(all[i].source, sources[i]) << i;
    EXPECT_EQ(taken[i].evaluation.ok, all[i].evaluation.ok);
  }
  EXPECT_FALSE(taken[4].evaluation.ok);  // a negative preview distance
  EXPECT_EQ(parts->rows(), 6);
  EXPECT_EQ(parts->repeated(), whole->repeated());
  EXPECT_EQ(parts->repeated(), 2);
  EXPECT_EQ(parts->from_store(), 1);
  EXPECT_EQ(parts->failed(), 1);
  // Rows that would sort before the taken ones are a misuse, not a silent reordering.
  EXPECT_THROW(parts->EvaluateBatch({{0.75}}, 1, 2), std::logic_error);
}

TEST(DesignEvaluator, ParallelEvaluationEqualsSerial) {
  const nlohmann::json design = testing::SeedSpec();
  std::vector<double> distances;
  for (int i = 0; i < 24; ++i) distances.push_back(0.2 * i);
  auto run = [&](int threads) {
    DesignEvaluator evaluator(design, "", {"/control/preview_distance"}, nullptr);
    evaluator.SetMetrics({"/rms/front/tyre_deflection", "/rms/body/heave_acceleration"}, {});
    ParallelFor(static_cast<long>(distances.size()), threads,
                [&](long i) { evaluator.Evaluate({distances[static_cast<size_t>(i)]}, i); });
    return evaluator.records();
  };
  const auto serial = run(1), parallel = run(2);
  ASSERT_EQ(serial.size(), parallel.size());
  for (size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(serial[i].values, parallel[i].values);
    EXPECT_EQ(serial[i].evaluation.metrics, parallel[i].evaluation.metrics) << i;
  }
}

// Computes a batch the way another rank would: from the task's bytes alone, with a function
// of its own built from the same study, in reverse order, delivering in groups.
class FromTextExecutor final : public TaskExecutor {
 public:
  void Run(const std::vector<Task>& tasks, TaskSink& sink) override {
    const TaskFunction function = MakeStudyTaskFunction(
        std::make_shared<const StudyDesigns>(testing::SeedSpec(), "", std::vector<std::string>{},
                                             std::vector<std::string>{"/control/preview_distance"}),
        MonteCarloOptions{});
    for (size_t k = tasks.size(); k-- > 0;) {
      Task copy = tasks[k];
      copy.local.reset();
      TaskOutcome outcome = function(copy, 1);
      outcome.local.reset();
      sink.Deliver(k, std::move(outcome));
      if (k % 3 == 0) sink.Flush();
    }
    sink.Flush();
    ++batches;
  }
  int ranks() const override { return 3; }
  int threads_per_rank() const override { return 1; }
  int batches = 0;
};

void ExpectSameRecords(const std::vector<EvaluationRecord>& a,
                       const std::vector<EvaluationRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].order, b[i].order);
    EXPECT_EQ(a[i].values, b[i].values) << i;
    EXPECT_EQ(a[i].source, b[i].source) << i;
    EXPECT_EQ(a[i].evaluation.ok, b[i].evaluation.ok) << i;
    EXPECT_EQ(a[i].evaluation.reason, b[i].evaluation.reason) << i;
    // Bit for bit (NaN where the metric is absent on both sides).
    ASSERT_EQ(a[i].evaluation.metrics.size(), b[i].evaluation.metrics.size());
    for (Eigen::Index k = 0; k < a[i].evaluation.metrics.size(); ++k) {
      const double x = a[i].evaluation.metrics[k], y = b[i].evaluation.metrics[k];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << i << " " << k;
    }
  }
}

TEST(DesignEvaluator, AnExecutorComputingFromTextGivesTheSameRecordsAndStore) {
  // Repeated points and a failing design (negative preview distance).
  const std::vector<std::vector<double>> points = {{0.5}, {1.0}, {-1.0}, {0.5}, {2.0}, {1.0}};
  auto run = [&](TaskExecutor* executor, const std::string& name) {
    const auto dir = testing::FreshDir(name);
    EvaluationStore store((dir / "e.sqlite").string());
    DesignEvaluator evaluator(testing::SeedSpec(), "", {"/control/preview_distance"}, &store);
    evaluator.SetExecutor(executor);
    evaluator.SetMetrics({"/rms/front/tyre_deflection", "/performance_index"}, {});
    evaluator.EvaluateBatch(points, 2);
    evaluator.Evaluate({2.0});
    EXPECT_EQ(evaluator.computed(), 4);
    EXPECT_EQ(evaluator.repeated(), 3);
    EXPECT_EQ(evaluator.failed(), 1);
    EXPECT_EQ(store.Count(), 4);
    return evaluator.records();
  };
  FromTextExecutor remote;
  const auto local = run(nullptr, "evaluator_local");
  const auto spread = run(&remote, "evaluator_spread");
  EXPECT_EQ(remote.batches, 1);  // the single evaluation repeats a design of the batch
  ExpectSameRecords(local, spread);
  EXPECT_EQ(local[2].evaluation.reason.rfind("invalid design: ", 0), 0u) << local[2].evaluation.reason;
}

TEST(DesignEvaluator, IndependentJobsRecordAsIfTheyHadRunInTurn) {
  auto run = [&](int concurrency) {
    const auto dir = testing::FreshDir("evaluator_jobs_" + std::to_string(concurrency));
    EvaluationStore store((dir / "e.sqlite").string());
    DesignEvaluator evaluator(testing::SeedSpec(), "", {"/control/preview_distance"}, &store);
    evaluator.SetMetrics({"/rms/front/tyre_deflection"}, {});
    evaluator.Evaluate({4.0});
    evaluator.RunIndependent(6, concurrency, [&](int job) {
      for (int k = 0; k < 3; ++k) evaluator.Evaluate({0.25 * job + 0.05 * k});
      // Every job asks for 3.0; only one computes it, whichever gets there first.
      evaluator.EvaluateBatch({{3.0}, {0.25 * job}}, 1);
    });
    evaluator.Evaluate({4.0});
    EXPECT_EQ(evaluator.computed(), 1 + 6 * 3 + 1);
    EXPECT_EQ(store.Count(), evaluator.computed());
    return evaluator.records();
  };
  const auto in_turn = run(1), side_by_side = run(4);
  ASSERT_EQ(in_turn.size(), 2u + 6 * 5);
  ExpectSameRecords(in_turn, side_by_side);
  // Job 0's request for 3.0 is the first row of that design.
  EXPECT_EQ(in_turn[4].values, std::vector<double>{3.0});
  EXPECT_EQ(in_turn[4].source, EvaluationSource::kComputed);
  EXPECT_EQ(in_turn[9].source, EvaluationSource::kRepeat);
  EXPECT_EQ(in_turn.back().source, EvaluationSource::kRepeat);
}

TEST(DesignEvaluator, AFailedJobIsRethrownAfterTheOthersEnded) {
  DesignEvaluator evaluator(testing::SeedSpec(), "", {"/control/preview_distance"}, nullptr);
  evaluator.SetMetrics({"/rms/front/tyre_deflection"}, {});
  std::atomic<int> ended{0};
  try {
    evaluator.RunIndependent(4, 2, [&](int job) {
      evaluator.Evaluate({0.5 * job});
      ++ended;
      if (job == 1 || job == 3) throw std::runtime_error("job " + std::to_string(job));
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 1");
  }
  EXPECT_EQ(ended.load(), 4);
  EXPECT_EQ(evaluator.records().size(), 4u);
}

}  // namespace
}  // namespace halfcar
