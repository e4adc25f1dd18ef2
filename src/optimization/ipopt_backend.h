#pragma once
// One Ipopt run (interior point, limited-memory BFGS Hessian) in unit coordinates.
#include <Eigen/Core>

#include "optimization/evaluation_tracker.h"

namespace halfcar::internal {

// A failed evaluation makes eval_f/eval_g return false, so Ipopt cuts its step back.
// Converged: Solve_Succeeded or Solved_To_Acceptable_Level.
RunStatus RunIpopt(EvaluationTracker& tracker, GradientProvider& gradient,
                   const Eigen::VectorXd& start_unit, const OptimizerOptions& options);

}  // namespace halfcar::internal
