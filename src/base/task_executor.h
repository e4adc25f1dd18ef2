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
  // Can use all threads of its rank (a Monte Carlo point: its realizations are the threads'
  // work), and its outcome does not depend on how many it is given: run one such task per rank
  // at a time with all of them, or side by side with fewer; otherwise one thread per task.
  bool whole_rank = false;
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

// Computes one task on `threads` threads (1 unless task.whole_rank). Thread-safe, and total:
// an exception becomes an outcome with failure kOther.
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

// The threads of this process: one-thread tasks on a pool of `threads` (ParallelFor), then
// whole-rank tasks `threads` at a time with one thread each while as many are left, the last
// (fewer than `threads`) side by side with the threads shared out evenly among them (the first
// threads mod count get one more). Each delivery is flushed at once.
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
