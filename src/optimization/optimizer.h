#pragma once
// Single-objective and Pareto optimization of a Problem with the registered optimizer
// libraries (Ipopt, NLopt: optimizer_backend.h) or pagmo2's NSGA-II.
// Optimizers work in unit coordinates (problem.h: ToUnit/FromUnit), so log-scaled weights
// spanning decades are as well conditioned as linear ones.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optimization/problem.h"

namespace halfcar {

// Derivatives of all metrics with respect to the unit coordinates: central differences, or
// the Jacobian the problem supplies with each evaluation (a study's exact gradients).
class GradientProvider {
 public:
  virtual ~GradientProvider() = default;
  // Jacobian (metrics x variables) at unit point u where `center` = evaluate(FromUnit(u)).
  // Returns false if any needed evaluation failed.
  virtual bool Jacobian(const Problem& problem, const Eigen::VectorXd& u,
                        const ProblemEvaluation& center, Eigen::MatrixXd& jacobian) = 0;
};

// Central differences with a per-variable step (relative to the unit box, one-sided at a
// bound), evaluated on `threads` threads (0 = all cores).
std::unique_ptr<GradientProvider> MakeCentralDifferenceGradient(int threads = 0,
                                                                double step = 1e-5);

// The Jacobian the problem supplied with the center evaluation, in unit coordinates (chain
// rule through UnitScale). Fails when the evaluation carries none or its needed rows are
// not finite.
std::unique_ptr<GradientProvider> MakeSuppliedGradient();

// The names of the registered optimizer libraries ("ipopt", "nlopt"), as a study names them.
std::vector<std::string> OptimizerLibraries();

// How gradient-based algorithms get the metrics' derivatives.
enum class GradientMethod {
  kExact,             // the problem's own Jacobian (Problem::supplies_jacobian); a problem
                      // without one is differentiated by central differences
  kFiniteDifference,  // central differences in unit coordinates, 2 evaluations per variable
};
const char* ToString(GradientMethod method);  // "exact", "finite_difference"

// Settings of one optimization (the `optimizer` block of a study; field names are its keys).
struct OptimizerOptions {
  std::string library = "ipopt";      // one of OptimizerLibraries()
  std::string algorithm;              // the library's algorithm ("": its default; NLopt's
                                      // names, e.g. LD_SLSQP, its default); Ipopt has none
  double relative_tolerance = 1e-6;   // in (0, 1): on the objective / variables
  // In (0, 1): allowed violation of the scaled constraints (metric - bound) / scale for a
  // design to count as feasible; also Ipopt's constr_viol_tol and NLopt's constraint tolerance.
  double constraint_tolerance = 1e-6;
  int max_evaluations = 2000;         // >= 1 design evaluations (gradient ones included)
  double max_time = 0;                // [s] >= 0, 0 = no limit
  int starts = 1;                     // in [1, 1000]; > 1: extra starts uniform in the unit box
  unsigned seed = 1;                  // for the extra starts and stochastic algorithms
  GradientMethod gradient = GradientMethod::kExact;
  bool verbose = false;

  // Whether the algorithm uses derivatives (Ipopt, NLopt's LD_/GD_ algorithms and wrappers
  // around them); derivative-free ones never ask for a gradient.
  bool UsesGradient() const;
  // Whether the library takes an algorithm name.
  bool TakesAlgorithm() const;
  // On failure *why names the field ("starts: 0 is not allowed (expected ...)").
  bool IsValid(std::string* why) const;
  // The algorithm as reports show it: the library's name for a library without algorithms,
  // else the algorithm (its default when none is given).
  std::string AlgorithmName() const;
};

// Whether an evaluation counts as feasible, as the optimizers judge it: it succeeded, every
// constrained metric is finite and every scaled violation (metric - bound) / scale is at most
// `constraint_tolerance`.
bool IsFeasible(const Problem& problem, const ProblemEvaluation& evaluation,
                double constraint_tolerance);
// The largest scaled violation (metric - bound) / scale of the evaluation's constraints, 0
// when it meets them all; infinity for a failed evaluation or a non-finite constrained metric.
double ConstraintViolation(const Problem& problem, const ProblemEvaluation& evaluation);


struct OptimizationResult {
  bool success = false;          // optimizer reported convergence and the best is feasible
  std::string termination;       // optimizer's own status name
  std::string message;           // one line for users
  Eigen::VectorXd x;             // best design (physical values)
  ProblemEvaluation best;               // its evaluation
  int evaluations = 0;           // problem.evaluate calls
  int failed_evaluations = 0;
  double wall_time = 0;          // [s]
  std::vector<double> best_history;  // best feasible objective after each evaluation
};

// Called after each evaluation (for progress on stderr).
using ProgressCallback = std::function<void(int evaluations, double best_objective,
                                            bool feasible)>;

// Minimizes problem.objectives[0] (sign-flipped if maximize) subject to problem.constraints,
// starting from the variables' `initial` (or `start`, unit coordinates, if non-empty).
OptimizationResult Optimize(const Problem& problem, const OptimizerOptions& options,
                            const Eigen::VectorXd& start_unit = {},
                            ProgressCallback progress = {});

enum class ParetoMethod { kEpsilonConstraint, kWeightedSum, kNsga2 };
const char* ToString(ParetoMethod method);  // "epsilon_constraint", "weighted_sum", "nsga2"

// Settings of a Pareto front (the `pareto` block of a study, plus its `optimizer` block for
// the single-objective runs of the sweeps).
struct ParetoOptions {
  ParetoMethod method = ParetoMethod::kEpsilonConstraint;
  int points = 20;        // in [2, 10000]
  unsigned seed = 1;
  int generations = 100;  // in [1, 100000], nsga2
  OptimizerOptions optimizer;
  // Hypervolume reference in the objectives' own values (maximized ones as they are);
  // empty: nadir + 0.1 (nadir - ideal) of the front found (pareto_front.h).
  Eigen::VectorXd reference_point;

  // The ranges above and optimizer.IsValid ("optimizer/starts: ..."); the checks against a
  // problem (2 or 3 objectives, reference point size) are ComputeParetoFront's.
  bool IsValid(std::string* why) const;
};

struct ParetoResult {
  std::vector<Eigen::VectorXd> x;        // non-dominated designs (physical values)
  std::vector<ProblemEvaluation> evaluations;   // their evaluations
  std::vector<Eigen::VectorXd> objectives;  // their objective values (own sense), by point
  Eigen::VectorXd reference_point;       // for the hypervolume, in objective space
  double hypervolume = 0;
  int knee = -1;                         // index into x of the knee point
  int evaluations_used = 0;
  int failed_evaluations = 0;
  double wall_time = 0;
  bool success = false;                  // a front of at least 2 points was found
  std::string message;
};

ParetoResult ComputeParetoFront(const Problem& problem, const ParetoOptions& options,
                                ProgressCallback progress = {});

// Throw InstallationError when the optimization needs a plugin that cannot be loaded
// (halfcar_ipopt.so for Ipopt, halfcar_nsga2.so for NSGA-II), so that a study can refuse
// before it creates any file; std::invalid_argument for a library that is not registered.
void RequireOptimizer(const OptimizerOptions& options);
void RequireParetoMethod(const ParetoOptions& options);

}  // namespace halfcar
