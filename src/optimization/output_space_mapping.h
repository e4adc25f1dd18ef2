#pragma once
// Output space mapping (zeroth order, Bandler et al.'s "output space mapping"): the optimum of
// an expensive "truth" (here the Monte Carlo simulation of the nonlinear car) found by
// re-optimizing a cheap model (the equivalent linearization) corrected by the truth's bias at
// the last iterate,
//   b_k = truth(x_k) - model(x_k),   x_{k+1} = argmin model(x) + b_k (constraints likewise),
// which keeps the model's exact gradients. A fixed point x* meets the truth's constraints where
// the model's corrected ones are active, and is the truth's optimum when the bias varies
// slowly against the metrics (exactly when the bias's gradient is parallel to the active
// constraints' and the objective's bias is constant); otherwise it is a nearby design that
// the truth confirms. Common random numbers (the same seeds at every iterate) make the truth a
// smooth function of x.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optimization/optimizer.h"
#include "optimization/problem.h"

namespace halfcar {

// The truth at a design: the values of the metrics it gives (indexed like
// Problem::metric_names; NaN for those it does not give, whose bias is 0) and their standard
// errors (0 for an exact truth).
struct TruthValue {
  bool ok = false;
  std::string reason;  // why the truth could not be had
  Eigen::VectorXd metrics, standard_error;
};
using TruthFunction = std::function<TruthValue(const Eigen::VectorXd& x)>;

struct MappingIterate {
  Eigen::VectorXd x;                 // physical values
  ProblemEvaluation model;           // the model's (uncorrected) evaluation at x
  TruthValue truth;
  Eigen::VectorXd bias;              // the bias x was optimized with (zero for iterate 0)
  OptimizationResult optimization;   // the run that found x (iterate 0: the given optimum's)
  // The metrics with the truth's values where it has them, the model's elsewhere.
  ProblemEvaluation Combined() const;
};

struct MappingResult {
  std::vector<MappingIterate> iterates;  // iterate 0 is the model's own optimum
  int chosen = 0;       // the iterate the truth confirms best (see CorrectByOutputSpaceMapping)
  bool settled = false; // the truth's objective changed by less than its standard error
  std::string message;  // one line: how it ended
};

// Starts from the model's optimum `x0` (its run `start`, whose best evaluation is the model's
// at x0) and iterates at most `max_iterations` corrected optimizations, each started from the
// last iterate. It settles when the truth's objective (or, if the truth does not give it,
// every metric it gives) changes between two iterates by no more than its standard error.
// `chosen` is the last iterate if it settled and the truth finds it feasible; else the
// truth-feasible iterate of best truth objective, or without one the least infeasible.
// A truth that fails ends the loop at the iterate before.
MappingResult CorrectByOutputSpaceMapping(const Problem& problem, const OptimizerOptions& options,
                                          const OptimizationResult& start,
                                          const TruthFunction& truth, int max_iterations,
                                          const std::function<void(int iteration)>& progress = nullptr);

}  // namespace halfcar
