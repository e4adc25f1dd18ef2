#pragma once
// A design-optimization problem as the optimizers see it: n bounded variables (each on a
// linear or log scale), a vector of metrics per design, one or more objectives among them
// and bound constraints on others. ProblemEvaluation may fail (no stabilizing controller,
// linearization not converged): a failure carries its reason and is reported to each
// optimizer in its own terms, never thrown through it.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace halfcar {

enum class VariableScale { kLinear, kLog };

struct Variable {
  std::string name;      // JSON Pointer into the design, e.g. "/control/preview_distance"
  double lower = 0;      // physical units
  double upper = 1;
  double initial = 0.5;
  VariableScale scale = VariableScale::kLinear;
};

// Result of evaluating one design.
struct ProblemEvaluation {
  bool ok = false;
  std::string reason;            // why it failed (empty when ok)
  Eigen::VectorXd metrics;       // all metrics, indexed like Problem::metric_names
  double wall_time = 0;          // [s]
  // d metrics / d variables in physical units (metrics x variables), when the problem
  // supplies exact derivatives (Problem::supplies_jacobian); NaN rows for metrics without one.
  Eigen::MatrixXd jacobian;
};

struct Objective {
  int metric = 0;                // index into metrics
  bool maximize = false;
  // Optional: the metrics whose largest value `metric` is (a worst case over scenarios; not
  // with maximize). max is not differentiable where two of them tie, so gradient-based
  // optimizers minimize its epigraph form instead: an extra variable t subject to each of
  // these <= t (Optimize, EpigraphProblem).
  std::vector<int> epigraph_of;
};

struct Constraint {
  int metric = 0;
  std::optional<double> min, max;
  // Typical magnitude the optimizers divide (metric - bound) by; default |bound|, or 1 for a
  // zero bound.
  std::optional<double> scale;
};

struct Problem {
  std::vector<Variable> variables;
  std::vector<std::string> metric_names;  // JSON Pointers into the evaluate output
  std::vector<Objective> objectives;
  std::vector<Constraint> constraints;
  // Evaluates the design at physical variable values x (thread-safe; may be called in
  // parallel for finite differences).
  std::function<ProblemEvaluation(const Eigen::VectorXd& x)> evaluate;
  // Optional: evaluates several designs at once (in parallel, or spread over processes) and
  // returns their evaluations in the order of `xs`. Results must not depend on how the work
  // is spread. When unset, EvaluateBatch calls `evaluate` on a pool of threads.
  std::function<std::vector<ProblemEvaluation>(const std::vector<Eigen::VectorXd>& xs)>
      evaluate_batch;
  // Whether every evaluation carries its Jacobian (exact derivatives of the objectives' and
  // constraints' metrics at least); the optimizers then need no finite differences.
  bool supplies_jacobian = false;
  // Optional: runs job(0), ..., job(count - 1), independent runs over this problem (the
  // sub-problems of a Pareto sweep), possibly side by side; returns when all have ended.
  // Each job must give the same result however the jobs are spread. When unset,
  // RunIndependent runs them one after another.
  std::function<void(int count, const std::function<void(int)>& job)> run_independent;
};

// problem.run_independent if set, else job(0), ..., job(count - 1) in turn.
void RunIndependent(const Problem& problem, int count, const std::function<void(int)>& job);

// The evaluations of `xs` in their order: problem.evaluate_batch if set, else
// problem.evaluate on `threads` threads (0 = all cores). An exception thrown by an evaluation
// becomes a failed ProblemEvaluation carrying its message.
std::vector<ProblemEvaluation> EvaluateBatch(const Problem& problem,
                                             const std::vector<Eigen::VectorXd>& xs,
                                             int threads = 0);

// Maps physical values to the optimizer's internal coordinates in [0, 1] per variable
// (log10 for log-scaled variables) and back.
Eigen::VectorXd ToUnit(const Problem& problem, const Eigen::VectorXd& x);
Eigen::VectorXd FromUnit(const Problem& problem, const Eigen::VectorXd& u);

// dx/du of FromUnit at physical point x: per variable (upper - lower) on a linear scale,
// x ln(10) log10(upper / lower) on a log scale.
Eigen::VectorXd UnitScale(const Problem& problem, const Eigen::VectorXd& x);

// Empty if the problem is well formed (bounds ordered, log bounds positive, initial inside,
// metric indices valid, constraint min <= max, evaluate set), else a one-line message naming
// the offending variable or constraint.
std::string CheckProblem(const Problem& problem);

}  // namespace halfcar
