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
  std::vector<size_t> shared, whole;
  for (size_t i = 0; i < tasks.size(); ++i) (tasks[i].whole_rank ? whole : shared).push_back(i);
  ParallelFor(static_cast<long>(shared.size()), threads_, [&](long k) {
    const size_t i = shared[static_cast<size_t>(k)];
    deliver(i, RunTaskSafely(function_, tasks[i], 1));
  });
  // Whole-rank tasks side by side, one thread each, while at least one per thread is left;
  // the rest one after another with every thread. Never slower than all one after another
  // (k such tasks of b equal pieces take b rounds instead of k ceil(b / threads)), and much
  // faster for tasks of few pieces: a Monte Carlo point of 12 realizations is 3 batches,
  // which kept one of two threads idle a third of the time.
  const size_t side_by_side = threads_ > 1 ? whole.size() / threads_ * threads_ : 0;
  ParallelFor(static_cast<long>(side_by_side), threads_, [&](long k) {
    const size_t i = whole[static_cast<size_t>(k)];
    deliver(i, RunTaskSafely(function_, tasks[i], 1));
  });
  for (size_t k = side_by_side; k < whole.size(); ++k) {
    deliver(whole[k], RunTaskSafely(function_, tasks[whole[k]], threads_));
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace halfcar
