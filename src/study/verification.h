#pragma once
// The Monte Carlo verification of the designs a study reports (study.verify, StudyVerify):
// each design is simulated with the nonlinear model and the same controller, and each
// objective and constraint metric `simulate` gives is compared with the equivalent-linear
// value the study reported. The simulations are tasks like the evaluations: they run on this
// process's threads or over the ranks of an MPI job, and the evaluation store keeps each one,
// so a rerun repeats none.
#include <optional>
#include <string>
#include <vector>

#include "base/task_executor.h"
#include "optimization/optimizer.h"
#include "spec/study_spec.h"
#include "study/design_evaluator.h"
#include "study/evaluation_store.h"
#include "study/optimize_study.h"
#include "study/study_problem.h"
#include "study/sweep_study.h"

namespace halfcar {

// A design a study reports, and its equivalent-linear evaluation.
struct ReportedDesign {
  std::string label;             // "optimum", "/road/speed = 20", "front 3", "knee", "best"
  std::vector<double> fixed;     // values of the fixed (for_each) paths
  std::vector<double> values;    // variable values
  ProblemEvaluation evaluation;  // as the study found it
  // A corrected optimum's bias per compared metric (StudyVerify::metrics' order), empty for
  // the others: the correction predicts that the Monte Carlo differs from the band-limited
  // linear value by it, and the Monte Carlo is compared with that.
  std::vector<double> bias;
  // A multi-scenario study's design in one scenario (its index, -1: none): VerifyDesigns
  // simulates each reported design in every scenario.
  int scenario = -1;
};

// The designs a study's result reports: a sweep's best point; an optimize study's optimum,
// or each for_each run's; a Pareto study's front in the order of pareto.csv (along the first
// objective), labelled "front 1", ..., its knee "knee". Designs without values (a run that
// found none) are left out.
std::vector<ReportedDesign> ReportedDesigns(const StudySpec& spec, const StudyProblem& problem,
                                            const SweepStudyResult* sweep,
                                            const OptimizeStudyResult* optimize,
                                            const ParetoResult* pareto);

// One metric of a verified design. The simulation's road is band-limited (its cut-off
// frequency) where the study's is not, so the linearization is judged against the same closed
// loop on the same band-limited road: `deviation` is the Monte Carlo value over the
// band-limited linear value, minus 1 (NaN where undefined), and `nonlinear_estimate`, the
// equivalent-linear value plus the Monte Carlo's difference from the band-limited linear one,
// is the nonlinear car's value on the study's road (its standard error the Monte Carlo's).
// `agrees` compares the Monte Carlo with the band-limited linear value (plus the bias of a
// corrected optimum: the correction's prediction).
struct MetricCheck {
  double equivalent_linear, band_limited_linear, monte_carlo, standard_error, nonlinear_estimate,
      deviation;
  std::optional<bool> agrees;  // none where the Monte Carlo gave no value or cannot judge it
};

// StudyVerify's rule: the Monte Carlo value within `standard_errors` standard errors of the
// reference or within `relative` of it.
bool MetricAgrees(const StudyVerify& verify, double reference, double monte_carlo,
                  double standard_error);

// Whether the Monte Carlo of `verify` can judge `metric`: the rare-event outputs (exceedance
// and lift-off probabilities, bump-stop hits per km) only when the road does not repeat within
// a realization's kept time. The spectral-line road repeats with the line spacing's period
// 2 pi / dw = frequencies / cutoff_frequency (10 s by default) up to its jitter, so within a
// longer record the rare events come in clusters, a few realizations hold most of them, and
// their mean and its standard error from the spread between realizations are biased low at
// the usual realization counts (docs/studies.md, "Verification by Monte Carlo"). "" if it can,
// else why not, in a sentence.
std::string UnjudgedReason(const StudyVerify& verify, const std::string& metric);

struct DesignVerification {
  ReportedDesign design;
  bool ok = false;      // the simulation ran
  std::string reason;   // why not (a diverged realization, an invalid design)
  std::vector<MetricCheck> metrics;  // StudyVerify::metrics' order
  bool judged = false;  // some metric was judged (not every one a rare event the road cannot judge)
  bool agrees = false;  // ok, judged and every judged metric agrees
  long realizations = 0;
  double wall_time = 0;  // [s] of the simulation (the original one if from the store)
  bool from_store = false;
};

struct VerificationResult {
  std::vector<DesignVerification> designs;
  long computed = 0, from_store = 0;
  double wall_time = 0;  // [s] of this verification
};

// Simulates (or takes from `store`) every design of `designs` with `verify`'s settings: the
// missing ones as one batch of tasks on `executor` (running MakeStudyTaskFunction; null: this
// process's threads, at most `threads`), each stored as it completes. A simulation that
// fails is a row with its reason, not an exception.
VerificationResult VerifyDesigns(const StudySpec& spec, const StudyVerify& verify,
                                 const DesignEvaluator& evaluator, const StudyProblem& problem,
                                 const std::vector<ReportedDesign>& designs, EvaluationStore& store,
                                 bool progress, TaskExecutor* executor, int threads);

// One line per design that disagrees (or whose simulation failed): "verification: knee: ...".
std::vector<std::string> VerificationWarnings(const StudyVerify& verify,
                                              const VerificationResult& result);

}  // namespace halfcar
