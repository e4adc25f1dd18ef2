#pragma once
// One Ipopt run (interior point, limited-memory BFGS Hessian) in unit coordinates, through
// the Ipopt plugin (optimization/ipopt_plugin_abi.h), loaded on first use.
#include <Eigen/Core>

#include "optimization/evaluation_tracker.h"

namespace halfcar::internal {

// Loads the plugin (once per process); throws InstallationError when it is missing or from
// another version.
void RequireIpoptPlugin();

// A failed evaluation makes Ipopt cut its step back. Converged: Solve_Succeeded or
// Solved_To_Acceptable_Level. An exception from an evaluation stops the run and is rethrown.
RunStatus RunIpopt(EvaluationTracker& tracker, GradientProvider& gradient,
                   const Eigen::VectorXd& start_unit, const OptimizerOptions& options);

}  // namespace halfcar::internal
