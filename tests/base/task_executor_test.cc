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
  for (int i = 0; i < 200; ++i) tasks.push_back({0, 1, std::to_string(i), {}});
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

// The most even shares the caps allow, by hand: one each, then one at a time in task order
// to those below their cap.
TEST(ShareThreads, EvenSharesWithinTheCaps) {
  EXPECT_EQ(ShareThreads(16, {8, 2, 8}), (std::vector<int>{7, 2, 7}));
  EXPECT_EQ(ShareThreads(16, std::vector<int>(12, 3)),
            (std::vector<int>{2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(ShareThreads(16, {3, 3, 3, 3}), (std::vector<int>{3, 3, 3, 3}));  // 4 idle
  EXPECT_EQ(ShareThreads(4, {100}), (std::vector<int>{4}));
  EXPECT_EQ(ShareThreads(5, {2, 100, 1}), (std::vector<int>{2, 2, 1}));
  EXPECT_EQ(ShareThreads(7, {0, -3, 9}), (std::vector<int>{1, 1, 5}));  // caps below 1 are 1
  EXPECT_EQ(ShareThreads(3, {2, 2, 2}), (std::vector<int>{1, 1, 1}));
  EXPECT_TRUE(ShareThreads(3, {}).empty());
  // Every share within [1, cap], and all threads used unless every task is at its cap.
  for (int threads = 1; threads <= 12; ++threads) {
    for (int count = 1; count <= threads; ++count) {
      std::vector<int> caps;
      for (int k = 0; k < count; ++k) caps.push_back(1 + (k * 5 + threads) % 4);
      const std::vector<int> share = ShareThreads(threads, caps);
      int used = 0, room = 0;
      for (int k = 0; k < count; ++k) {
        EXPECT_GE(share[k], 1);
        EXPECT_LE(share[k], caps[k]);
        used += share[k];
        room += caps[k] - share[k];
      }
      EXPECT_TRUE(used == threads || room == 0) << threads << " " << count;
      EXPECT_LE(used, threads);
    }
  }
}

// Tasks below the threads that can use only a few get only those: 3 tasks of at most 2
// threads on 8 threads take 2 each (6), not 3, 3, 2.
TEST(LocalTaskExecutor, TasksGetNoMoreThreadsThanTheyCanUse) {
  LocalTaskExecutor executor(Square, 8);
  std::vector<Task> tasks;
  for (int i = 0; i < 3; ++i) tasks.push_back({0, 2, std::to_string(i), {}});
  Collect sink(tasks.size());
  executor.Run(tasks, sink);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(sink.outcomes[static_cast<size_t>(i)].output, std::to_string(i * i) + "/2");
  }
}

// 6 tasks that can use 8 threads each on 4 threads: the first 4 side by side with one thread
// each, the last 2 side by side with two each; never more threads at once than the executor
// has.
TEST(LocalTaskExecutor, TasksOfSeveralThreadsRunSideBySideWhileOnePerThreadIsLeft) {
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
  for (int i = 0; i < 6; ++i) tasks.push_back({0, 8, std::to_string(i), {}});
  Collect sink(tasks.size());
  executor.Run(tasks, sink);
  EXPECT_LE(most.load(), 4);
  // Four with one thread each, then the last two side by side with two each.
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(sink.outcomes[static_cast<size_t>(i)].output,
              std::to_string(i * i) + (i < 4 ? "/1" : "/2"));
  }
  // Fewer such tasks than threads: side by side, the threads shared out (2, 1, 1);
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
  executor.Run({{0, 1, "1", {}}, {0, 1, "2", {}}}, sink);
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
  std::vector<Task> tasks(10, Task{0, 1, "3", {}});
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
      for (int i = 0; i < 50; ++i) tasks.push_back({0, 1, std::to_string(100 * c + i), {}});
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
