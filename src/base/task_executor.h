#pragma once
// Batches of independent tasks, computed wherever an executor puts them: on the threads of
// this process (LocalTaskExecutor) or over the ranks of an MPI job (distributed/). A task is
// text in, text out, computed by the same TaskFunction on every rank, so an outcome does not
// depend on where, when or next to what its task ran.
#include <any>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace halfcar {

struct Task {
  int kind = 0;             // what the TaskFunction computes (its own numbering)
  // The most threads the task can use (a Monte Carlo point: one per batch of its
  // realizations), values below 1 counting as 1; its outcome does not depend on how many it
  // is given. Executors give it 1 to max_threads (never more than a rank has) and run such
  // tasks side by side, sharing a rank's threads among them.
  int max_threads = 1;
  std::string input;
  std::any local;           // `input` already parsed, for this process only (never sent)
};

enum class TaskFailure : std::uint8_t { kNone, kInput, kSolver, kOther };

struct TaskOutcome {
  TaskFailure failure = TaskFailure::kNone;
  std::string reason;       // why it failed (empty when it did not)
  std::string output;
  double wall_time = 0;     // [s] of the computation
  std::any local;           // `output` before it became text, when computed in this process

  bool ok() const { return failure == TaskFailure::kNone; }
};

// Computes one task on `threads` threads (1 to task.max_threads). Thread-safe, and total: an
// exception becomes an outcome with failure kOther.
using TaskFunction = std::function<TaskOutcome(const Task& task, int threads)>;

// Where a batch's outcomes go: one call at a time, in completion order.
class TaskSink {
 public:
  virtual ~TaskSink() = default;
  virtual void Deliver(size_t index, TaskOutcome outcome) = 0;
  // After a group of deliveries (commits them, e.g. to a store in one transaction).
  virtual void Flush() {}
};

class TaskExecutor {
 public:
  virtual ~TaskExecutor() = default;
  // Computes every task and hands each outcome to `sink`; returns once all are delivered.
  // Thread-safe: batches submitted from several threads are computed side by side. An
  // exception thrown by the sink is rethrown here after the batch.
  virtual void Run(const std::vector<Task>& tasks, TaskSink& sink) = 0;
  virtual int ranks() const = 0;
  virtual int threads_per_rank() const = 0;
};

// Threads for `caps.size()` tasks run side by side on `threads` threads (no more tasks than
// threads), task i using at most caps[i] (below 1: 1): one each, then the rest dealt out one
// at a time in task order to those below their cap, round after round. The most even shares
// the caps allow (16 threads, caps 8, 2, 8: 7, 2, 7; 16 threads, 12 tasks of cap 3: 2, 2, 2,
// 2, then 1 each); threads no task can use stay idle.
std::vector<int> ShareThreads(int threads, const std::vector<int>& caps);

// The threads of this process: one-thread tasks on a pool of `threads` (ParallelFor), then
// the tasks that can use more, `threads` at a time with one thread each while as many are
// left (a task given fewer threads than it can use does the same work: one each wastes
// none), the last (fewer than `threads`) side by side with ShareThreads. Each delivery is
// flushed at once.
class LocalTaskExecutor final : public TaskExecutor {
 public:
  LocalTaskExecutor(TaskFunction function, int threads);
  void Run(const std::vector<Task>& tasks, TaskSink& sink) override;
  int ranks() const override { return 1; }
  int threads_per_rank() const override { return threads_; }

 private:
  TaskFunction function_;
  int threads_;
};

// `function` made total: what it throws becomes a kOther outcome with the message.
TaskOutcome RunTaskSafely(const TaskFunction& function, const Task& task, int threads);

}  // namespace halfcar
