#pragma once
// Evaluates study designs: a design is the study's base with values at its paths
// (StudyDesigns); the evaluator serves the designs the evaluation store has, computes the
// others (on this process's threads, or through a TaskExecutor over the ranks of an MPI job)
// and stores their outcomes. Designs, tasks, outcomes and store records are values, not
// documents: a metric is resolved to its place among an evaluation's outputs once per output
// layout. Failures (invalid design, no stabilizing controller, linearization not converged)
// are outcomes with a reason, never exceptions.
//
// Rows are recorded in an order that does not depend on where or when anything ran: a batch
// in the order of its points, independent jobs (RunIndependent) as if they had run one after
// another. A design is computed at most once per run, even when batches of several threads
// ask for it at the same moment.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "base/task_executor.h"
#include "model/design_parameter.h"
#include "optimization/problem.h"
#include "solver/output_table.h"
#include "study/design_numbering.h"
#include "study/evaluation_store.h"
#include "study/study_designs.h"
#include "study/study_tasks.h"

namespace halfcar {

struct DesignOutcome {
  bool ok = false;
  std::string reason;
  // The evaluation's outputs (empty on failure): values in the layout's order, derivatives
  // of its differentiable outputs along the gradient's parameters (with exact gradients).
  std::shared_ptr<const OutputLayout> layout;
  std::vector<double> values;
  Eigen::MatrixXd gradient;
  double wall_time = 0;   // [s] of the computation (the original one if from the store)
  bool from_store = false;
  std::string key;        // the store key (bytes)

  // The value at `pointer`, if the outputs have a number there.
  std::optional<double> Value(std::string_view pointer) const;
};

// Where a recorded evaluation came from.
enum class EvaluationSource {
  kComputed,  // computed in this run (first row of this design)
  kStore,     // a record of an earlier run
  kRepeat,    // a design an earlier row of this run already has
};
const char* ToString(EvaluationSource source);

// One evaluation as listed in evaluations.csv.
struct EvaluationRecord {
  long order = 0;                 // row position: sweep point index or call sequence
  std::vector<double> fixed;      // values of the fixed (for_each) paths
  std::vector<double> values;     // variable values
  ProblemEvaluation evaluation;
  EvaluationSource source = EvaluationSource::kComputed;
};

class DesignEvaluator {
 public:
  // `store` may be null (no resume).
  DesignEvaluator(std::shared_ptr<const StudyDesigns> designs, EvaluationStore* store);
  // The designs of `design` with values at `variable_paths` (and, set by SetFixed, at
  // `fixed_paths`).
  DesignEvaluator(nlohmann::json design, std::string base_dir,
                  std::vector<std::string> variable_paths, EvaluationStore* store,
                  std::vector<std::string> fixed_paths = {});

  // Computes through `executor` (running MakeStudyTaskFunction, study_tasks.h), which must
  // outlive the evaluations; null (the default): on this process, each batch on the
  // `threads` it is given and single evaluations in the calling thread.
  void SetExecutor(TaskExecutor* executor) { executor_ = executor; }
  TaskExecutor* executor() const { return executor_; }
  // The metrics of every evaluation, by JSON Pointer into the evaluate output (a label's
  // value is the index of its text among the row's labels). `required`
  // metrics must be finite numbers in every successful output, else the evaluation fails
  // (e.g. /performance_index of a passive design). Not thread-safe.
  void SetMetrics(std::vector<std::string> metric_names, std::vector<std::string> required);
  // Exact derivatives of the outputs `outputs` (JSON Pointers; empty: every differentiable
  // output) with respect to the variables (which must all name continuous design fields, in
  // this order): each evaluation then also carries its "gradient" block and
  // ProblemEvaluation::jacobian, NaN in the rows of the other outputs. Records computed with
  // other gradients are kept apart in the store. Not thread-safe.
  void SetGradient(std::vector<DesignParameter> parameters, std::vector<std::string> outputs = {});
  bool gradient() const { return !gradient_.empty(); }
  // The values at the fixed (for_each) paths of the designs evaluated from now on; not
  // thread-safe.
  void SetFixed(std::vector<double> values);
  const StudyDesigns& designs() const { return *designs_; }

  // The complete design document at these variable values.
  nlohmann::json DesignAt(const std::vector<double>& values) const;
  // The same with other values of the fixed paths (e.g. an earlier for_each value).
  nlohmann::json DesignAt(const std::vector<double>& values,
                          const std::vector<double>& fixed_values) const;

  // Thread-safe; computed in the calling thread, never through the executor. Not recorded.
  // With scenarios: the shared design (the study's own, unpatched).
  DesignOutcome EvaluateDesign(const std::vector<double>& values);
  // The point's design in every scenario (one outcome, the study's own design, without
  // scenarios), on the threads SetThreads gives. Not recorded.
  std::vector<DesignOutcome> EvaluateScenarios(const std::vector<double>& values);
  // The complete design document of scenario s at these values.
  nlohmann::json ScenarioDesignAt(const std::vector<double>& values, int s) const;
  // The threads a single evaluation's scenarios run on (without an executor); default 1.
  void SetThreads(int threads) { threads_ = std::max(1, threads); }
  // Thread-safe; recorded with `order` (-1 = call sequence).
  ProblemEvaluation Evaluate(const std::vector<double>& values, long order = -1);
  // Evaluates the designs of `points` on `threads` threads or the executor (each distinct
  // design once) and records them in the order of `points`, with orders first_order,
  // first_order + 1, ... (first_order -1: the next numbers of the call sequence). The records
  // and counts do not depend on the thread or rank count or on which evaluation finishes
  // first. `done` (optional) is called with the number of designs settled so far.
  std::vector<ProblemEvaluation> EvaluateBatch(const std::vector<std::vector<double>>& points,
                                               int threads, long first_order = -1,
                                               const std::function<void(long)>& done = nullptr);
  // Runs job(0), ..., job(count - 1), up to `concurrency` at a time on threads of their own.
  // Their evaluations are recorded as if the jobs had run one after another in index order
  // at this point of the call sequence, whatever the concurrency. After all jobs have ended
  // the exception of the lowest-numbered failed job, if any, is rethrown.
  void RunIndependent(int count, int concurrency, const std::function<void(int)>& job);
  ProblemEvaluation Metrics(const DesignOutcome& outcome) const;
  // A point's metrics from its outcome in every scenario (StudyDesigns order): a metric of
  // one scenario (/scenarios/<name>/...) from that scenario's, an aggregate
  // (/scenarios/max|mean|weighted/...) over all of them, with derivatives along the point's
  // values (a shared variable's column sums its scenarios' derivatives: it moves all of them).
  ProblemEvaluation Metrics(const std::vector<DesignOutcome>& outcomes) const;

  const std::vector<std::string>& metric_names() const { return metric_names_; }
  // The names of a point's values: the variables' paths (with scenarios, per_scenario ones
  // once per scenario as /scenarios/<name><path>; StudyDesigns::columns).
  const std::vector<std::string>& variable_paths() const { return designs_->columns(); }
  const std::vector<std::string>& fixed_paths() const { return designs_->fixed_paths(); }
  // The rows recorded and not yet taken, sorted by order.
  std::vector<EvaluationRecord> records() const;
  // The same, forgotten here: what a long sweep hands on (to evaluations.csv) chunk by chunk,
  // so that its memory does not grow with its rows. Their orders continue those taken
  // before. Rows recorded later must not sort before them: take between batches of the main
  // call sequence, with no RunIndependent job running (a row that would sort before a taken
  // one throws std::logic_error).
  std::vector<EvaluationRecord> TakeRecords();
  long rows() const;                            // rows recorded, taken or not
  long computed() const { return computed_; }  // designs computed (solver runs)
  long from_store() const;                      // rows served from earlier runs' records
  long repeated() const;                        // rows repeating an earlier row's design
  long failed() const { return failed_; }       // failed rows

 private:
  // A sequence of evaluations that records in call order: the main one, and one per job of
  // RunIndependent (position prefix {parent position, job index}).
  struct Stream {
    const DesignEvaluator* owner = nullptr;
    std::vector<long> prefix;
    long next = 0;
  };
  struct Row {
    std::vector<long> position;  // lexicographic: the row order
    long design = 0;             // DesignIdLocked of its key
    std::vector<double> fixed, values;
    ProblemEvaluation evaluation;
  };
  // A design some batch is settling; the others asking for it wait for its outcome.
  struct Pending {
    bool done = false;
    bool abandoned = false;  // its batch failed
    DesignOutcome outcome;
  };
  class BatchSink;

  // Where each metric sits among the values of one output layout, and the row of its
  // derivatives among the layout's differentiable outputs (-1: none).
  struct MetricPlaces {
    std::vector<int> offset, gradient_row;
    std::vector<int> required;  // indices into the metrics
  };
  // A metric as the scenarios give it: the output pointer, of one scenario (-1: without
  // scenarios) or an aggregate over all.
  struct MetricSource {
    std::string output;
    int scenario = -1;
    ScenarioAggregate over = ScenarioAggregate::kNone;
  };

  // The design at these values with the current fixed values and gradient.
  DesignValues ValuesOf(const std::vector<double>& values) const;
  // The point's design in every scenario (ValuesOf without scenarios).
  std::vector<DesignValues> ScenarioValuesOf(const std::vector<double>& point) const;
  // The key of a point's row: its design's, or its scenarios' keys one after another.
  static std::string RowKey(const std::vector<std::string>& keys);
  // The store key of a design: the study's digest (its designs, the gradient's parameters),
  // then the values' bytes.
  std::string KeyOf(const DesignValues& design) const;
  // The task that computes it (with its gradient when exact gradients are on).
  Task TaskOf(const DesignValues& design) const;
  // The outcome of a record (computed now or stored): decoded, its layout found; a record
  // that does not decode is a failed outcome saying so.
  DesignOutcome OutcomeOf(const std::string& key, const DesignValues& design, bool ok,
                          std::string reason, const std::string& output, double wall_time) const;
  const MetricPlaces& PlacesIn(const std::shared_ptr<const OutputLayout>& layout) const;

  std::shared_ptr<const StudyDesigns> designs_;
  EvaluationStore* store_;
  TaskExecutor* executor_ = nullptr;
  TaskFunction function_;
  std::vector<std::string> metric_names_, required_;
  std::vector<MetricSource> sources_;  // one per metric
  int threads_ = 1;
  std::vector<DesignParameter> gradient_;
  std::vector<std::string> gradient_outputs_;
  std::string key_prefix_;  // KeyOf's digest
  std::vector<std::string> scenario_prefixes_;  // the same of each scenario's designs
  std::vector<double> fixed_values_;
  // Layouts by id, and the metrics' places in each (filled on first use).
  mutable std::mutex layouts_mutex_;
  mutable std::map<std::uint64_t, std::shared_ptr<const OutputLayout>> layouts_;
  mutable std::map<std::uint64_t, MetricPlaces> places_;
  mutable std::mutex mutex_;
  std::condition_variable settled_;
  std::vector<Row> rows_;
  Stream main_;
  // Each distinct design's number (rows refer to it by number): the rows of a long sweep hold
  // their metrics and nothing of the size of a design, nor its digest.
  DesignNumbering numbering_;
  std::vector<bool> computed_here_;  // by design number: computed in this run
  // Of the rows taken so far: each design number's first row was among them; how many there
  // were, and of which source; the position of the last (rows sort after it).
  std::vector<bool> taken_design_;
  long taken_ = 0, taken_from_store_ = 0, taken_repeated_ = 0;
  std::vector<long> last_taken_;
  std::map<std::string, std::shared_ptr<Pending>> pending_;
  std::atomic<long> computed_{0}, failed_{0};
  static thread_local Stream* stream_;

  Stream& CurrentStreamLocked();
  long DesignIdLocked(const std::string& key);
  // Positions of `count` rows: first_order, ... in the current stream's prefix, or its next
  // `count` sequence numbers.
  std::vector<std::vector<long>> ReservePositions(long count, long first_order);
  // The outcomes of `designs` (distinct `keys`), from the store, from a batch already
  // settling them or computed through `executor`.
  std::vector<DesignOutcome> Settle(const std::vector<DesignValues>& designs,
                                    const std::vector<std::string>& keys, TaskExecutor& executor,
                                    const std::function<void(long)>& done);
  void Complete(const std::string& key, DesignOutcome outcome);
  void RecordLocked(const DesignOutcome& outcome, const std::vector<double>& values,
                    std::vector<long> position);
  // A point's row from its scenarios' outcomes.
  void RecordLocked(const std::vector<DesignOutcome>& outcomes, const std::vector<double>& values,
                    std::vector<long> position);
  // The untaken rows as records, sorted, with their sources following the taken rows.
  std::vector<EvaluationRecord> RecordsLocked() const;
};

}  // namespace halfcar
