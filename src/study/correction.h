#pragma once
// The correction of an optimize study's optimum by Monte Carlo (study.verify.correct): for
// each run, output space mapping (optimization/output_space_mapping.h) with the equivalent
// linearization as the model and the Monte Carlo simulation of the nonlinear car, with the
// verification's settings, as the truth. The same seeds at every iterate (common random
// numbers) make the simulated values a smooth function of the design. Simulations go through
// the evaluation store (the verification's records, study/verification.h), corrected
// optimizations' evaluations through the study's evaluator like any other.
#include <string>
#include <vector>

#include "optimization/output_space_mapping.h"
#include "optimization/problem.h"
#include "study/verification.h"

namespace halfcar {

struct CorrectedRun {
  std::string label;           // "optimum", "<for_each path> = <value>", "front 3", "knee"
  std::vector<double> fixed;   // the for_each value, if any
  bool best = false;           // its corrected design is best_design.json (the optimum, the knee)
  Problem model;               // what was corrected: the study's problem, or a Pareto point's
  MappingResult mapping;       // iterate 0: the linear optimum
  // The simulation of each iterate, in order. The truth the mapping sees is their
  // nonlinear_estimate: the equivalent-linear value plus the Monte Carlo's difference from the
  // band-limited linear value, so the bias is the linearization's alone, not the simulated
  // road's cut-off.
  std::vector<DesignVerification> simulations;
};

// One CorrectedRun per run of `optimum` that found a design (in run order).
std::vector<CorrectedRun> CorrectOptimizeStudy(const StudySpec& spec, const StudyProblem& problem,
                                               DesignEvaluator& evaluator, EvaluationStore& store,
                                               const OptimizeStudyResult& optimum, bool progress,
                                               TaskExecutor* executor, int threads);

// A Pareto study's front, point by point in pareto.csv's order: the first objective minimized
// with the others held at the point's own (linear) levels, from the point, on the
// linearization plus the Monte Carlo bias. One CorrectedRun per point that was evaluated,
// labelled as the verification labels it ("front 3", "knee").
std::vector<CorrectedRun> CorrectParetoStudy(const StudySpec& spec, const StudyProblem& problem,
                                             DesignEvaluator& evaluator, EvaluationStore& store,
                                             const ParetoResult& front, bool progress,
                                             TaskExecutor* executor, int threads);

// The designs the corrected study reports: each run's corrected optimum (labelled as the run,
// with the bias it was optimized with) and its linear optimum ("linear optimum", or
// "<label> linear").
std::vector<ReportedDesign> CorrectedDesigns(const StudySpec& spec, const StudyProblem& problem,
                                             const std::vector<CorrectedRun>& runs);

}  // namespace halfcar
