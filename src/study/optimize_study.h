#pragma once
// An optimize study: one optimization of the study's objective under its constraints, or,
// with `for_each`, one per value of that design field, each started from the previous
// optimum (neighbouring speeds have neighbouring optima).
#include <vector>

#include "optimization/optimizer.h"
#include "spec/study_spec.h"
#include "study/design_evaluator.h"
#include "study/study_problem.h"

namespace halfcar {

struct OptimizeStudyResult {
  std::vector<double> for_each_values;   // empty without for_each
  std::vector<OptimizationResult> runs;  // one per for_each value, or the single run
};

OptimizeStudyResult RunOptimizeStudy(const StudySpec& spec, const StudyProblem& problem,
                                     DesignEvaluator& evaluator, bool progress);

}  // namespace halfcar
