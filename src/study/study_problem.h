#pragma once
// What the runner of every study kind shares: the optimization problem over the study's
// variables and metrics, evaluated through the study's DesignEvaluator (store, records).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimization/problem.h"
#include "spec/study_spec.h"
#include "study/design_evaluator.h"

namespace halfcar {

struct StudyProblem {
  Problem problem;                   // evaluate and evaluate_batch record every design
  // Every number of the evaluate output by JSON Pointer, then every label (its value the
  // label's index), of every output layout the study's designs can have.
  std::vector<std::string> metrics;
  std::vector<const OutputDeclaration*> declarations;  // each metric's row of the output table
  // Plausibility warnings (solver/plausibility.h) of the first design and of the variables'
  // values, each naming where.
  std::vector<std::string> warnings;

  // Index of `metric` in `metrics` (and in ProblemEvaluation::metrics).
  int MetricIndex(const std::string& metric) const;
  // The metric's value in an evaluation (NaN for a failed one).
  double Metric(const ProblemEvaluation& evaluation, const std::string& metric) const;
};

// Evaluates the study's first design (sweep: the first point; otherwise the variables'
// initial values) and checks that every metric the study names is a number among the outputs
// the study's designs have (its layout's, and the other law's where a sweep varies the law):
// InputError naming /study/objectives/0/metric, ..., the closest output and the places the
// design has, if not; SolverError if the first design cannot be evaluated at all. Batches of
// designs are evaluated on `threads` threads.
StudyProblem MakeStudyProblem(const StudySpec& spec, DesignEvaluator& evaluator, int threads);

// Whether the study's optimizer gets exact gradients: a gradient-based optimize or Pareto
// study (Ipopt, NLopt LD_/GD_) whose optimizer block does not ask for finite differences.
bool UsesExactGradient(const StudySpec& spec);

// The design values where the study starts: the first sweep point, or the initial values.
std::vector<double> FirstDesignValues(const StudySpec& spec);

}  // namespace halfcar
