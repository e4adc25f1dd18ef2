#pragma once
// Evaluates study designs: applies variable values to the design document by JSON Pointer,
// serves repeated designs from the evaluation store, otherwise runs `evaluate` and stores the
// outcome. Failures (invalid design, no stabilizing controller, linearization not converged)
// are outcomes with a reason, never exceptions.
#include <atomic>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "model/design_parameter.h"
#include "optimization/problem.h"
#include "study/evaluation_store.h"

namespace halfcar {

struct DesignOutcome {
  bool ok = false;
  std::string reason;
  nlohmann::json output;  // the evaluate output without its spec echo (null on failure)
  double wall_time = 0;   // [s] of the computation (the original one if from the store)
  bool from_store = false;
  std::string key;        // canonical design text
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
  // `store` may be null (no resume). `required` metrics must be numbers in every successful
  // output, else the evaluation fails (e.g. /performance_index of a passive design).
  DesignEvaluator(nlohmann::json design, std::string base_dir,
                  std::vector<std::string> variable_paths, EvaluationStore* store);

  void SetMetrics(std::vector<std::string> metric_names, std::vector<std::string> required);
  // Exact derivatives of every output with respect to the variables (which must all name
  // continuous design fields, in this order): each evaluation then also carries its
  // "gradient" block and ProblemEvaluation::jacobian. Records computed with and without
  // gradients are kept apart in the store. Not thread-safe.
  void SetGradient(std::vector<DesignParameter> parameters);
  bool gradient() const { return !gradient_.empty(); }
  // Values applied before the variables (the for_each path); not thread-safe.
  void SetFixed(std::vector<std::string> paths, std::vector<double> values);

  // The complete design document at these variable values.
  nlohmann::json DesignAt(const std::vector<double>& values) const;
  // The same with other values of the fixed paths (e.g. an earlier for_each value).
  nlohmann::json DesignAt(const std::vector<double>& values,
                          const std::vector<double>& fixed_values) const;

  // Thread-safe. Not recorded.
  DesignOutcome EvaluateDesign(const std::vector<double>& values);
  // Thread-safe; recorded with `order` (-1 = call sequence).
  ProblemEvaluation Evaluate(const std::vector<double>& values, long order = -1);
  // Evaluates the designs of `points` on `threads` threads (each distinct design once) and
  // records them in the order of `points`, with orders first_order, first_order + 1, ...
  // (first_order -1: the next numbers of the call sequence). The records and counts do not
  // depend on the thread count or on which evaluation finishes first. `done` (optional) is
  // called with the number of designs computed so far.
  std::vector<ProblemEvaluation> EvaluateBatch(const std::vector<std::vector<double>>& points,
                                               int threads, long first_order = -1,
                                               const std::function<void(long)>& done = nullptr);
  ProblemEvaluation Metrics(const DesignOutcome& outcome) const;

  const std::vector<std::string>& metric_names() const { return metric_names_; }
  const std::vector<std::string>& variable_paths() const { return variable_paths_; }
  const std::vector<std::string>& fixed_paths() const { return fixed_paths_; }
  // Records sorted by order.
  std::vector<EvaluationRecord> records() const;
  long computed() const { return computed_; }      // designs computed (solver runs)
  long from_store() const { return from_store_; }  // rows served from earlier runs' records
  long repeated() const { return repeated_; }      // rows repeating an earlier row's design
  long failed() const { return failed_; }          // failed rows

 private:
  nlohmann::json design_;
  std::string base_dir_;
  std::vector<std::string> variable_paths_;
  EvaluationStore* store_;
  std::vector<std::string> metric_names_, required_;
  std::vector<DesignParameter> gradient_;
  std::vector<std::string> fixed_paths_;
  std::vector<double> fixed_values_;
  mutable std::mutex mutex_;
  std::vector<EvaluationRecord> records_;
  long sequence_ = 0;
  std::set<std::string> computed_here_, recorded_;

  // Records an outcome under the lock held by the caller.
  ProblemEvaluation RecordLocked(const DesignOutcome& outcome, const std::vector<double>& values,
                                 long order);
  std::atomic<long> computed_{0}, from_store_{0}, repeated_{0}, failed_{0};
};

}  // namespace halfcar
