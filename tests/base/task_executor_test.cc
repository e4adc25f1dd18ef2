#include "base/task_executor.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

// Collects outcomes by index and counts flushes.
class Collect final : public TaskSink {
 public:
  explicit Collect(size_t n) : outcomes(n) {}
  void Deliver(size_t index, TaskOutcome outcome) override {
    ++delivered;
    outcomes.at(index) = std::move(outcome);
  }
  void Flush() override { ++flushes; }
  std::vector<TaskOutcome> outcomes;
  int delivered = 0, flushes = 0;
};

TaskOutcome Square(const Task& task, int threads) {
  TaskOutcome o;
  const long v = std::stol(task.input);
  o.output = std::to_string(v * v) + "/" + std::to_string(threads);
  return o;
}

TEST(LocalTaskExecutor, DeliversEveryOutcomeByIndexAndFlushesEach) {
  LocalTaskExecutor executor(Square, 3);
  EXPECT_EQ(executor.ranks(), 1);
  EXPECT_EQ(executor.threads_per_rank(), 3);
  std::vector<Task> tasks;
  for (int i = 0; i < 200; ++i) tasks.push_back({0, false, std::to_string(i), {}});
  Collect sink(tasks.size());
  executor.Run(tasks, sink);
  EXPECT_EQ(sink.delivered, 200);
  EXPECT_EQ(sink.flushes, 200);
  for (int i = 0; i < 200; ++i) {
    EXPECT_TRUE(sink.outcomes[static_cast<size_t>(i)].ok());
    EXPECT_EQ(sink.outcomes[static_cast<size_t>(i)].output, std::to_string(i * i) + "/1");
  }
  Collect none(0);
  executor.Run({}, none);
  EXPECT_EQ(none.delivered, 0);
}

// 6 whole-rank tasks on 4 threads: the first 4 side by side with one thread each, the last 2
// side by side with two each; never more threads at once than the executor has.
TEST(LocalTaskExecutor, WholeRankTasksRunSideBySideWhileOnePerThreadIsLeft) {
  // The threads of the tasks running at once never exceed the executor's.
  std::atomic<int> busy{0}, most{0};
  LocalTaskExecutor executor(
      [&](const Task& task, int threads) {
        const int now = busy += threads;
        most = std::max(most.load(), now);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        busy -= threads;
        return Square(task, threads);
      },
      4);
  std::vector<Task> tasks;
  for (int i = 0; i < 6; ++i) tasks.push_back({0, true, std::to_string(i), {}});
  Collect sink(tasks.size());
  executor.Run(tasks, sink);
  EXPECT_LE(most.load(), 4);
  // Four with one thread each, then the last two side by side with two each.
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(sink.outcomes[static_cast<size_t>(i)].output,
              std::to_string(i * i) + (i < 4 ? "/1" : "/2"));
  }
  // Fewer whole-rank tasks than threads: side by side, the threads shared out (2, 1, 1);
  // one alone takes them all; one thread: one after another.
  most = 0;
  Collect few(3);
  executor.Run({tasks.begin(), tasks.begin() + 3}, few);
  EXPECT_LE(most.load(), 4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(few.outcomes[static_cast<size_t>(i)].output, std::to_string(i * i) + (i == 0 ? "/2" : "/1"));
  }
  Collect alone(1);
  executor.Run({tasks.begin() + 5, tasks.begin() + 6}, alone);
  EXPECT_EQ(alone.outcomes[0].output, "25/4");
  LocalTaskExecutor single(Square, 1);
  Collect one(tasks.size());
  single.Run(tasks, one);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(one.outcomes[static_cast<size_t>(i)].output, std::to_string(i * i) + "/1");
}

TEST(LocalTaskExecutor, WhatTheFunctionThrowsIsAFailedOutcome) {
  LocalTaskExecutor executor([](const Task&, int) -> TaskOutcome { throw std::runtime_error("no"); },
                             2);
  Collect sink(2);
  executor.Run({{0, false, "1", {}}, {0, false, "2", {}}}, sink);
  for (const TaskOutcome& o : sink.outcomes) {
    EXPECT_EQ(o.failure, TaskFailure::kOther);
    EXPECT_EQ(o.reason, "no");
  }
}

TEST(LocalTaskExecutor, ASinkErrorIsRethrownAfterTheBatch) {
  class Failing final : public TaskSink {
   public:
    void Deliver(size_t, TaskOutcome) override { throw std::runtime_error("sink"); }
  } sink;
  LocalTaskExecutor executor(Square, 2);
  std::vector<Task> tasks(10, Task{0, false, "3", {}});
  EXPECT_THROW(executor.Run(tasks, sink), std::runtime_error);
}

TEST(LocalTaskExecutor, BatchesFromSeveralThreadsRunSideBySide) {
  LocalTaskExecutor executor(Square, 2);
  std::vector<std::thread> callers;
  std::mutex mutex;
  std::set<std::string> seen;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&, c] {
      std::vector<Task> tasks;
      for (int i = 0; i < 50; ++i) tasks.push_back({0, false, std::to_string(100 * c + i), {}});
      Collect sink(tasks.size());
      executor.Run(tasks, sink);
      std::lock_guard lock(mutex);
      for (const auto& o : sink.outcomes) seen.insert(o.output);
    });
  }
  for (auto& t : callers) t.join();
  EXPECT_EQ(seen.size(), 200u);
}

}  // namespace
}  // namespace halfcar
