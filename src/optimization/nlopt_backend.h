#pragma once
// One NLopt run in unit coordinates, any algorithm by name.
#include <string>

#include <Eigen/Core>

#include "optimization/evaluation_tracker.h"

namespace halfcar::internal {

// A parsed algorithm name: "LN_COBYLA", or "OUTER:INNER" for the algorithms that need a
// subsidiary optimizer ("AUGLAG:LD_LBFGS", "G_MLSL_LDS:LN_BOBYQA").
struct NloptAlgorithmChoice {
  int outer = -1;  // nlopt_algorithm
  int inner = -1;  // -1: none
  bool global = false;            // G* algorithm: runs until the budget, no tolerances
  bool uses_gradient = false;     // some part is an LD_/GD_ algorithm
  bool handles_inequalities = false;
};

// Throws nothing; `error` gets the message of CheckNloptAlgorithm on a bad name.
bool ParseNloptAlgorithm(const std::string& name, NloptAlgorithmChoice& choice,
                         std::string& error);

// A failed evaluation returns FailedObjectiveValue for the objective and +1 (infeasible)
// for every scaled constraint; a failed gradient is returned as zero. Constraints on an
// algorithm that cannot take them are passed through NLOPT_AUGLAG around it.
// Converged: a tolerance reached (SUCCESS, FTOL_, XTOL_REACHED, STOPVAL_REACHED), or for a
// global algorithm also the evaluation or time budget spent.
RunStatus RunNlopt(EvaluationTracker& tracker, GradientProvider& gradient,
                   const Eigen::VectorXd& start_unit, const OptimizerOptions& options,
                   unsigned seed);

}  // namespace halfcar::internal
