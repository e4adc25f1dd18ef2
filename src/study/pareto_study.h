#pragma once
// A Pareto study: the non-dominated designs of two or three objectives under the study's
// constraints, by epsilon-constraint, weighted sum or NSGA-II.
#include "optimization/optimizer.h"
#include "spec/study_spec.h"
#include "study/study_problem.h"

namespace halfcar {

ParetoResult RunParetoStudy(const StudySpec& spec, const StudyProblem& problem, bool progress);

}  // namespace halfcar
