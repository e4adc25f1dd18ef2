// The cluster executor under mpirun: rank 0 runs the tests with one executor over every rank,
// the other ranks serve it until the tests are done. Without MPI (or not under mpirun) the
// cluster has one rank and the executor computes on this process's threads.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "distributed/cluster.h"

namespace halfcar {
namespace {

// Four threads per rank (on two cores: the tasks sleep), so that tasks of two threads can pair up.
constexpr int kThreads = 4;
constexpr int kSquare = 0, kSleep = 1, kFail = 2, kThrow = 3, kWhole = 4;

// The rank a task ran on, as the process id (every rank is a process).
std::string Where() { return std::to_string(::getpid()); }

std::atomic<int> whole_running{0};

TaskOutcome Compute(const Task& task, int threads) {
  TaskOutcome o;
  const long v = std::stol(task.input);
  switch (task.kind) {
    case kSquare:
      o.output = std::to_string(v * v);
      break;
    case kSleep:
      std::this_thread::sleep_for(std::chrono::microseconds(v));
      o.output = Where();
      break;
    case kFail:
      o.failure = TaskFailure::kSolver;
      o.reason = "design " + task.input + " diverged";
      break;
    case kThrow:
      throw std::runtime_error("thrown by " + task.input);
    case kWhole: {
      const int running = ++whole_running;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      --whole_running;
      o.output = std::to_string(threads) + " " + std::to_string(running);
      break;
    }
  }
  o.wall_time = 1e-3 * static_cast<double>(v);
  return o;
}

std::unique_ptr<TaskExecutor> executor;
int ranks = 1;

class Collect final : public TaskSink {
 public:
  explicit Collect(size_t n) : outcomes(n) {}
  void Deliver(size_t index, TaskOutcome outcome) override {
    ++delivered;
    outcomes.at(index) = std::move(outcome);
  }
  void Flush() override { ++flushes; }
  std::vector<TaskOutcome> outcomes;
  size_t delivered = 0, flushes = 0;
};

std::vector<Task> Tasks(int kind, int count, int scale = 1, int max_threads = 1) {
  std::vector<Task> tasks;
  for (int i = 0; i < count; ++i) tasks.push_back({kind, max_threads, std::to_string(scale * i), {}});
  return tasks;
}

TEST(ClusterExecutor, EveryTaskOnceWithItsOwnOutcome) {
  EXPECT_EQ(executor->ranks(), ranks);
  EXPECT_EQ(executor->threads_per_rank(), kThreads);
  const auto tasks = Tasks(kSquare, 3000);
  Collect sink(tasks.size());
  executor->Run(tasks, sink);
  EXPECT_EQ(sink.delivered, tasks.size());
  EXPECT_GE(sink.flushes, 1u);
  for (size_t i = 0; i < tasks.size(); ++i) {
    ASSERT_TRUE(sink.outcomes[i].ok()) << i;
    EXPECT_EQ(sink.outcomes[i].output, std::to_string(i * i)) << i;
    EXPECT_EQ(sink.outcomes[i].wall_time, 1e-3 * static_cast<double>(i));
  }
  Collect none(0);
  executor->Run({}, none);
  EXPECT_EQ(none.delivered, 0u);
}

TEST(ClusterExecutor, UnevenTasksReachEveryRank) {
  // Costs 0.2 ms to 2 ms, mixed: every rank ends up with some.
  std::vector<Task> tasks;
  for (int i = 0; i < 400; ++i) tasks.push_back({kSleep, 1, std::to_string(i % 2 ? 2000 : 200), {}});
  Collect sink(tasks.size());
  executor->Run(tasks, sink);
  std::set<std::string> where;
  for (const TaskOutcome& o : sink.outcomes) where.insert(o.output);
  EXPECT_EQ(static_cast<int>(where.size()), ranks);
}

TEST(ClusterExecutor, FailuresAndExceptionsAreOutcomes) {
  std::vector<Task> tasks = Tasks(kFail, 20);
  for (const Task& t : Tasks(kThrow, 20)) tasks.push_back(t);
  Collect sink(tasks.size());
  executor->Run(tasks, sink);
  for (size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(sink.outcomes[i].failure, TaskFailure::kSolver);
    EXPECT_EQ(sink.outcomes[i].reason, "design " + std::to_string(i) + " diverged");
    EXPECT_EQ(sink.outcomes[20 + i].failure, TaskFailure::kOther);
    EXPECT_EQ(sink.outcomes[20 + i].reason, "thrown by " + std::to_string(i));
  }
}

TEST(ClusterExecutor, BatchesFromSeveralThreadsRunSideBySide) {
  std::vector<std::thread> callers;
  std::atomic<int> wrong{0};
  for (int c = 0; c < 6; ++c) {
    callers.emplace_back([&, c] {
      for (int round = 0; round < 5; ++round) {
        std::vector<Task> tasks;
        for (int i = 0; i < 1 + 37 * c; ++i) {
          tasks.push_back({kSquare, 1, std::to_string(1000 * c + i), {}});
        }
        Collect sink(tasks.size());
        executor->Run(tasks, sink);
        for (size_t i = 0; i < tasks.size(); ++i) {
          const long v = 1000 * c + static_cast<long>(i);
          if (sink.outcomes[i].output != std::to_string(v * v)) ++wrong;
        }
      }
    });
  }
  for (auto& t : callers) t.join();
  EXPECT_EQ(wrong.load(), 0);
}

// Tasks that can use several threads. Over MPI ranks each gets as many as it can use, at
// most the rank's, and a rank runs side by side as many as its threads allow: tasks of 2
// threads in pairs on 4 threads, tasks of 8 alone with all 4. In one process
// (LocalTaskExecutor) they run one thread each while one per thread is left, the last (fewer
// than the threads) side by side with the threads shared out (ShareThreads).
TEST(ClusterExecutor, TasksOfSeveralThreadsShareARanksThreads) {
  struct Case {
    int max_threads, count;
    std::vector<int> one_process;  // the threads each task gets in one process, by hand
  };
  // In one process (4 threads): 4 tasks, one each; 3 of 2: 2, 1, 1; 3 of 8: 2, 1, 1; 1: 4.
  const Case cases[] = {{2, 4 * ranks, {1, 1, 1, 1}},
                        {2, 3, {2, 1, 1}},
                        {8, 3 * ranks, {2, 1, 1}},
                        {8, 1, {4}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(std::to_string(c.count) + " tasks of " + std::to_string(c.max_threads) + " threads");
    const auto tasks = Tasks(kWhole, c.count, 1, c.max_threads);
    Collect sink(tasks.size());
    executor->Run(tasks, sink);
    int most_running = 0;
    for (size_t i = 0; i < tasks.size(); ++i) {
      const std::string& output = sink.outcomes[i].output;
      const int threads = std::stoi(output), running = std::stoi(output.substr(output.find(' ')));
      most_running = std::max(most_running, running);
      if (ranks > 1) {
        EXPECT_EQ(threads, std::min(c.max_threads, kThreads)) << i;
        EXPECT_LE(running * threads, kThreads) << i;
        continue;
      }
      ASSERT_EQ(c.one_process.size(), tasks.size());
      EXPECT_EQ(threads, c.one_process[i]) << i << ": " << output;
    }
    // Pairs did run side by side somewhere (a rank holding two starts both at once).
    if (ranks > 1 && c.max_threads == 2 && c.count >= 4) {
      EXPECT_EQ(most_running, 2);
    }
  }
}

TEST(ClusterExecutor, ASinkErrorIsRethrownAndTheNextBatchRuns) {
  class Failing final : public TaskSink {
   public:
    void Deliver(size_t index, TaskOutcome) override {
      if (index == 7) throw std::runtime_error("cannot store");
    }
  } failing;
  const auto tasks = Tasks(kSquare, 50);
  EXPECT_THROW(executor->Run(tasks, failing), std::runtime_error);
  Collect sink(tasks.size());
  executor->Run(tasks, sink);
  EXPECT_EQ(sink.delivered, tasks.size());
}

}  // namespace
}  // namespace halfcar

int main(int argc, char** argv) {
  using namespace halfcar;
  Cluster cluster(&argc, &argv);
  if (cluster.rank() != 0) {
    cluster.Serve(Compute, kThreads);
    return 0;
  }
  ranks = cluster.size();
  executor = cluster.MakeExecutor(Compute, kThreads);
  ::testing::InitGoogleTest(&argc, argv);
  const int code = RUN_ALL_TESTS();
  executor.reset();  // releases the other ranks
  return code;
}
