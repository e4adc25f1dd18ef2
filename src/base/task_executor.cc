#include "base/task_executor.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

#include "base/parallel_for.h"

namespace halfcar {

TaskOutcome RunTaskSafely(const TaskFunction& function, const Task& task, int threads) {
  try {
    return function(task, threads);
  } catch (const std::exception& error) {
    TaskOutcome outcome;
    outcome.failure = TaskFailure::kOther;
    outcome.reason = error.what();
    return outcome;
  } catch (...) {
    TaskOutcome outcome;
    outcome.failure = TaskFailure::kOther;
    outcome.reason = "unknown exception";
    return outcome;
  }
}

LocalTaskExecutor::LocalTaskExecutor(TaskFunction function, int threads)
    : function_(std::move(function)),
      threads_(threads > 0 ? threads
                           : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {}

std::vector<int> ShareThreads(int threads, const std::vector<int>& caps) {
  std::vector<int> share(caps.size(), 1);
  int left = threads - static_cast<int>(caps.size());
  for (bool dealt = true; left > 0 && dealt;) {
    dealt = false;
    for (size_t i = 0; i < caps.size() && left > 0; ++i) {
      if (share[i] < caps[i]) ++share[i], --left, dealt = true;
    }
  }
  return share;
}

void LocalTaskExecutor::Run(const std::vector<Task>& tasks, TaskSink& sink) {
  std::mutex mutex;
  std::exception_ptr error;
  auto deliver = [&](size_t i, TaskOutcome outcome) {
    std::lock_guard lock(mutex);
    if (error) return;
    try {
      sink.Deliver(i, std::move(outcome));
      sink.Flush();
    } catch (...) {
      error = std::current_exception();
    }
  };
  std::vector<size_t> shared, multi;
  for (size_t i = 0; i < tasks.size(); ++i) (tasks[i].max_threads > 1 ? multi : shared).push_back(i);
  ParallelFor(static_cast<long>(shared.size()), threads_, [&](long k) {
    const size_t i = shared[static_cast<size_t>(k)];
    deliver(i, RunTaskSafely(function_, tasks[i], 1));
  });
  // Tasks that can use more threads side by side, one thread each, while at least one per
  // thread is left; then the rest (fewer than threads) side by side as well, the threads
  // shared out among them (16 threads, 12 tasks: 4 with 2 threads, 8 with 1). A task of few
  // pieces cannot use many threads: a Monte Carlo point of 12 realizations is 3 batches of
  // 4, so run one after another with every thread, 12 such points on 16 threads kept 13 of
  // them idle. The shares are fixed when the tasks start, which suits tasks of equal size
  // (the points of one Monte Carlo figure): a task that ends early leaves its threads idle
  // until the others end.
  const size_t side_by_side = multi.size() / static_cast<size_t>(threads_) * static_cast<size_t>(threads_);
  ParallelFor(static_cast<long>(side_by_side), threads_, [&](long k) {
    const size_t i = multi[static_cast<size_t>(k)];
    deliver(i, RunTaskSafely(function_, tasks[i], 1));
  });
  const long rest = static_cast<long>(multi.size() - side_by_side);
  if (rest > 0) {
    std::vector<int> caps;
    for (size_t k = side_by_side; k < multi.size(); ++k) caps.push_back(tasks[multi[k]].max_threads);
    const std::vector<int> share = ShareThreads(threads_, caps);
    ParallelFor(rest, static_cast<int>(rest), [&](long k) {
      const size_t i = multi[side_by_side + static_cast<size_t>(k)];
      deliver(i, RunTaskSafely(function_, tasks[i], share[static_cast<size_t>(k)]));
    });
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace halfcar
