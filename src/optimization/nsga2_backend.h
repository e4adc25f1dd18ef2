#pragma once
// NSGA-II (pagmo2) for ComputeParetoFront: a population evolved in the unit box, objectives
// in the minimize sense, constraints by domination (pagmo's NSGA-II has none of its own).
#include <vector>

#include <Eigen/Core>

#include "optimization/optimizer.h"
#include "optimization/problem.h"

namespace halfcar::internal {

// A design and its evaluation.
struct DesignPoint {
  Eigen::VectorXd x;  // physical variable values
  ProblemEvaluation evaluation;
};

struct Nsga2Outcome {
  std::vector<DesignPoint> feasible;  // the final population's feasible members
  int evaluations = 0;
  int failed = 0;
};

// Loads the plugin on first use (once per process); throws InstallationError when it is
// missing or from another version.
void RequireNsga2Plugin();

// Population: options.points rounded up to a multiple of 4 (at least 8), as pagmo requires;
// options.generations generations from options.seed.
Nsga2Outcome RunNsga2(const Problem& problem, const ParetoOptions& options,
                      ProgressCallback progress);

}  // namespace halfcar::internal
