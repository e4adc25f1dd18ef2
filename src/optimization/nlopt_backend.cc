#include "optimization/nlopt_backend.h"

#include <nlopt.h>

#include <cstring>
#include <vector>

#include "optimization/optimizer_backend.h"

namespace halfcar::internal {
namespace {

bool NeedsSubsidiary(nlopt_algorithm a) {
  return a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_G_MLSL ||
         a == NLOPT_G_MLSL_LDS;
}

bool HandlesInequalities(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_LD_MMA: case NLOPT_LD_CCSAQ: case NLOPT_LN_COBYLA: case NLOPT_GN_ISRES:
    case NLOPT_GN_ORIG_DIRECT: case NLOPT_GN_ORIG_DIRECT_L: case NLOPT_LD_SLSQP:
    case NLOPT_GN_AGS: case NLOPT_AUGLAG: case NLOPT_AUGLAG_EQ: case NLOPT_LN_AUGLAG:
    case NLOPT_LD_AUGLAG: case NLOPT_LN_AUGLAG_EQ: case NLOPT_LD_AUGLAG_EQ:
      return true;
    default:
      return false;
  }
}

int FromName(const std::string& name) {
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    if (name == nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a))) return a;
  }
  return -1;
}

struct Context {
  EvaluationTracker* tracker;
  PointCache* cache;
  nlopt_opt opt;
  bool stopped = false;
};

void StopIfOutOfBudget(Context& context) {
  if (context.tracker->BudgetExhausted() || context.tracker->TimeExhausted()) {
    context.stopped = true;
    nlopt_force_stop(context.opt);
  }
}

double Objective(unsigned n, const double* x, double* grad, void* data) {
  Context& context = *static_cast<Context*>(data);
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(x, n);
  const ProblemEvaluation& evaluation = context.cache->At(u);
  double value;
  if (evaluation.ok) {
    value = context.tracker->ScaledObjective(evaluation);
  } else {
    value = FailedObjectiveValue(context.tracker->largest_objective_magnitude());
  }
  if (grad != nullptr) {
    const Eigen::MatrixXd* jacobian = evaluation.ok ? context.cache->JacobianAt(u) : nullptr;
    Eigen::Map<Eigen::VectorXd> g(grad, n);
    if (jacobian != nullptr) {
      g = context.tracker->ObjectiveGradient(*jacobian);
    } else {
      g.setZero();
    }
  }
  StopIfOutOfBudget(context);
  return value;
}

void Constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  Context& context = *static_cast<Context*>(data);
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(x, n);
  const ProblemEvaluation& evaluation = context.cache->At(u);
  Eigen::Map<Eigen::VectorXd> values(result, m);
  if (evaluation.ok) {
    values = context.tracker->ScaledInequalities(evaluation);
  } else {
    values.setOnes();
  }
  if (grad != nullptr) {
    // Row-major m x n, as NLopt stores it.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> g(
        grad, m, n);
    const Eigen::MatrixXd* jacobian = evaluation.ok ? context.cache->JacobianAt(u) : nullptr;
    if (jacobian != nullptr) {
      g = context.tracker->InequalityJacobian(*jacobian);
    } else {
      g.setZero();
    }
  }
  StopIfOutOfBudget(context);
}

void SetTolerances(nlopt_opt opt, const OptimizerOptions& options) {
  nlopt_set_xtol_rel(opt, options.relative_tolerance);
  nlopt_set_ftol_rel(opt, options.relative_tolerance);
  // Unit box: an absolute step is relative to the variable's range; needed for optima at 0.
  nlopt_set_xtol_abs1(opt, options.relative_tolerance);
}

}  // namespace

bool ParseNloptAlgorithm(const std::string& name, NloptAlgorithmChoice& choice,
                         std::string& error) {
  const std::string examples =
      "an NLopt algorithm name such as LD_SLSQP, LD_MMA, LN_COBYLA, LN_BOBYQA, GN_ISRES, "
      "GN_DIRECT_L, GN_CRS2_LM or OUTER:INNER for AUGLAG/G_MLSL (e.g. AUGLAG:LD_LBFGS)";
  choice = NloptAlgorithmChoice{};
  const auto colon = name.find(':');
  const std::string outer_name = name.substr(0, colon);
  const std::string inner_name = colon == std::string::npos ? "" : name.substr(colon + 1);
  choice.outer = FromName(outer_name);
  if (choice.outer < 0 || (colon != std::string::npos && inner_name.empty())) {
    error = "unknown NLopt algorithm '" + name + "'; expected " + examples;
    return false;
  }
  const auto outer = static_cast<nlopt_algorithm>(choice.outer);
  if (NeedsSubsidiary(outer) != (colon != std::string::npos)) {
    error = NeedsSubsidiary(outer)
                ? "NLopt algorithm '" + name + "' needs a subsidiary one: write " +
                      outer_name + ":<algorithm>, e.g. " + outer_name + ":LN_BOBYQA"
                : "NLopt algorithm '" + outer_name + "' takes no subsidiary algorithm; expected " +
                      examples;
    return false;
  }
  if (!inner_name.empty()) {
    choice.inner = FromName(inner_name);
    if (choice.inner < 0 || NeedsSubsidiary(static_cast<nlopt_algorithm>(choice.inner))) {
      error = "unknown NLopt subsidiary algorithm '" + inner_name + "' in '" + name +
              "'; expected " + examples;
      return false;
    }
  }
  auto is_global = [](const std::string& n) { return !n.empty() && n[0] == 'G'; };
  auto is_gradient = [](const std::string& n) { return n.size() > 1 && n[1] == 'D'; };
  const bool augmented_lagrangian = outer == NLOPT_AUGLAG || outer == NLOPT_AUGLAG_EQ;
  choice.global = augmented_lagrangian ? is_global(inner_name) : is_global(outer_name);
  choice.uses_gradient = is_gradient(outer_name) || is_gradient(inner_name);
  choice.handles_inequalities = HandlesInequalities(outer);
  return true;
}

RunStatus RunNlopt(EvaluationTracker& tracker, GradientProvider& gradient,
                   const Eigen::VectorXd& start_unit, const OptimizerOptions& options,
                   unsigned seed) {
  RunStatus status;
  NloptAlgorithmChoice choice;
  std::string error;
  if (!ParseNloptAlgorithm(options.algorithm, choice, error)) {
    status.termination = "INVALID_ARGS";
    status.message = error;
    return status;
  }
  const unsigned n = static_cast<unsigned>(start_unit.size());
  const int m = tracker.inequality_count();
  nlopt_srand(seed);  // for the *_RAND, ISRES, CRS, MLSL, ESCH algorithms

  nlopt_algorithm outer = static_cast<nlopt_algorithm>(choice.outer);
  nlopt_opt inner = nullptr;
  if (choice.inner >= 0) {
    inner = nlopt_create(static_cast<nlopt_algorithm>(choice.inner), n);
  } else if (m > 0 && !choice.handles_inequalities) {
    // The algorithm takes bounds only: penalize the constraints with an augmented
    // Lagrangian around it.
    inner = nlopt_create(outer, n);
    outer = NLOPT_AUGLAG;
  }
  nlopt_opt opt = nlopt_create(outer, n);
  Context context{&tracker, nullptr, opt};
  PointCache cache(tracker, gradient);
  context.cache = &cache;

  const std::vector<double> lower(n, 0.0), upper(n, 1.0);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, Objective, &context);
  if (m > 0) {
    const std::vector<double> tolerances(m, options.constraint_tolerance);
    nlopt_add_inequality_mconstraint(opt, m, Constraints, &context, tolerances.data());
  }
  if (!choice.global) SetTolerances(opt, options);
  if (inner != nullptr) {
    if (!choice.global) SetTolerances(inner, options);
    nlopt_set_local_optimizer(opt, inner);
  }
  // Safety net; the tracker's budget (gradient evaluations included) stops it first.
  nlopt_set_maxeval(opt, options.max_evaluations);
  if (options.max_time > 0) nlopt_set_maxtime(opt, options.max_time);

  std::vector<double> x(start_unit.data(), start_unit.data() + n);
  double value = 0;
  const nlopt_result result = nlopt_optimize(opt, x.data(), &value);
  nlopt_destroy(opt);
  if (inner != nullptr) nlopt_destroy(inner);

  status.termination = nlopt_result_to_string(result);
  if (result == NLOPT_FORCED_STOP && context.stopped) {
    status.termination = tracker.BudgetExhausted() ? "MAXEVAL_REACHED" : "MAXTIME_REACHED";
  }
  const bool budget_spent =
      status.termination == "MAXEVAL_REACHED" || status.termination == "MAXTIME_REACHED";
  status.converged = result == NLOPT_SUCCESS || result == NLOPT_FTOL_REACHED ||
                     result == NLOPT_XTOL_REACHED || result == NLOPT_STOPVAL_REACHED ||
                     (choice.global && budget_spent);
  if (!status.converged) {
    status.message = budget_spent ? "budget spent before NLopt " + options.algorithm +
                                        " converged"
                                  : "NLopt " + options.algorithm + " ended with " +
                                        status.termination;
  }
  return status;
}

namespace {

class Nlopt final : public OptimizerBackend {
 public:
  std::string_view name() const override { return "nlopt"; }
  bool takes_algorithm() const override { return true; }
  std::string default_algorithm() const override { return "LD_SLSQP"; }
  std::string CheckAlgorithm(const std::string& algorithm) const override {
    NloptAlgorithmChoice choice;
    std::string error;
    ParseNloptAlgorithm(algorithm, choice, error);
    return error;
  }
  bool UsesGradient(const std::string& algorithm) const override {
    NloptAlgorithmChoice choice;
    std::string error;
    return ParseNloptAlgorithm(algorithm, choice, error) && choice.uses_gradient;
  }
  RunStatus Run(EvaluationTracker& tracker, GradientProvider& gradient,
                const Eigen::VectorXd& start_unit, const OptimizerOptions& options,
                unsigned seed) const override {
    return RunNlopt(tracker, gradient, start_unit, options, seed);
  }
};

}  // namespace

const OptimizerBackend& NloptBackend() {
  static const Nlopt backend;
  return backend;
}

}  // namespace halfcar::internal
