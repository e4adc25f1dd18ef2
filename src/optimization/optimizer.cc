// Optimize (optimizer.h): option checks, multi-start, the run of the options' backend.
#include "optimization/optimizer.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "base/errors.h"
#include "base/number_rule.h"
#include "optimization/evaluation_tracker.h"
#include "optimization/optimizer_backend.h"

namespace halfcar {
namespace {

// Better = feasible before infeasible, then lower objective (or lower violation).
bool Better(const Problem& problem, const std::vector<internal::ScaledInequality>& inequalities,
            double tolerance, const OptimizationResult& a, const OptimizationResult& b) {
  if (!a.best.ok) return false;
  if (!b.best.ok) return true;
  const double va = internal::MaxViolation(inequalities, a.best.metrics);
  const double vb = internal::MaxViolation(inequalities, b.best.metrics);
  const bool fa = va <= tolerance, fb = vb <= tolerance;
  if (fa != fb) return fa;
  if (!fa) return va < vb;
  return internal::MinimizeSenseObjective(problem, 0, a.best.metrics) <
         internal::MinimizeSenseObjective(problem, 0, b.best.metrics);
}

}  // namespace

std::vector<std::string> OptimizerLibraries() {
  std::vector<std::string> names;
  for (const internal::OptimizerBackend* b : internal::OptimizerBackends()) names.emplace_back(b->name());
  return names;
}

bool OptimizerOptions::IsValid(std::string* why) const {
  const internal::OptimizerBackend* backend = internal::FindOptimizerBackend(library);
  if (!backend) {
    std::string allowed;
    for (const std::string& name : OptimizerLibraries()) allowed += (allowed.empty() ? "" : ", ") + name;
    return Invalid(why, NotAllowed("library", "\"" + library + "\"", "one of " + allowed));
  }
  if (const std::string error = backend->CheckAlgorithm(algorithm); !error.empty()) {
    return Invalid(why, NotAllowed("algorithm", "\"" + algorithm + "\"", error));
  }
  return CheckSetting("relative_tolerance", relative_tolerance, {0.0, 1.0, true, true}, why) &&
         CheckSetting("constraint_tolerance", constraint_tolerance, {0.0, 1.0, true, true},
                      why) &&
         CheckSetting("max_evaluations", max_evaluations, NumberRule::Count(1), why) &&
         CheckSetting("max_time", max_time, NumberRule::NonNegative(), why) &&
         CheckSetting("starts", starts, NumberRule::Count(1, 1000), why) &&
         CheckSetting("seed", seed, NumberRule::Count(0, 2147483647), why);
}

const char* ToString(GradientMethod method) {
  return method == GradientMethod::kExact ? "exact" : "finite_difference";
}

bool OptimizerOptions::UsesGradient() const {
  return internal::BackendOf(*this).UsesGradient(AlgorithmName());
}

bool OptimizerOptions::TakesAlgorithm() const { return internal::BackendOf(*this).takes_algorithm(); }

std::string OptimizerOptions::AlgorithmName() const {
  const internal::OptimizerBackend& backend = internal::BackendOf(*this);
  if (!backend.takes_algorithm()) return std::string(backend.name());
  return algorithm.empty() ? backend.default_algorithm() : algorithm;
}

bool IsFeasible(const Problem& problem, const ProblemEvaluation& evaluation,
                double constraint_tolerance) {
  if (!evaluation.ok) return false;
  for (const Constraint& c : problem.constraints) {
    if (!std::isfinite(evaluation.metrics[c.metric])) return false;
  }
  return internal::MaxViolation(internal::MakeInequalities(problem), evaluation.metrics) <=
         constraint_tolerance;
}

double ConstraintViolation(const Problem& problem, const ProblemEvaluation& evaluation) {
  if (!evaluation.ok) return std::numeric_limits<double>::infinity();
  for (const Constraint& c : problem.constraints) {
    if (!std::isfinite(evaluation.metrics[c.metric])) return std::numeric_limits<double>::infinity();
  }
  return internal::MaxViolation(internal::MakeInequalities(problem), evaluation.metrics);
}

void RequireOptimizer(const OptimizerOptions& options) { internal::BackendOf(options).Require(); }

namespace {

OptimizationResult OptimizeDirect(const Problem& problem, const OptimizerOptions& options,
                                  const Eigen::VectorXd& start_unit, ProgressCallback progress);

// The epigraph form of min_x max_k f_k(x): min over (x, t) of t subject to f_k(x) - t <= 0
// and the problem's own constraints. Smooth where the max is not (two f_k tie at a minimax
// optimum), so gradient-based optimizers converge on it. t's range is taken from the start
// design: four times the larger of |max f_k| and the spread of the f_k about max f_k.
OptimizationResult OptimizeEpigraph(const Problem& problem, const OptimizerOptions& options,
                                    const Eigen::VectorXd& start_unit, ProgressCallback progress) {
  const Objective objective = problem.objectives.front();
  const Eigen::Index n = static_cast<Eigen::Index>(problem.variables.size());
  const Eigen::Index m = static_cast<Eigen::Index>(problem.metric_names.size());
  Eigen::VectorXd x0(n);
  if (start_unit.size() == n) {
    x0 = FromUnit(problem, start_unit.cwiseMax(0.0).cwiseMin(1.0));
  } else {
    for (Eigen::Index i = 0; i < n; ++i) x0[i] = problem.variables[static_cast<size_t>(i)].initial;
  }
  const ProblemEvaluation first = internal::SafeEvaluate(problem, x0);
  double top = -std::numeric_limits<double>::infinity(), bottom = -top;
  for (int k : objective.epigraph_of) {
    const double v = first.ok ? first.metrics[k] : NAN;
    top = std::max(top, v);
    bottom = std::min(bottom, v);
  }
  // A start that fails gives no range: the max itself, as derivative-free optimizers see it.
  if (!first.ok || !std::isfinite(top) || !std::isfinite(bottom)) {
    return OptimizeDirect(problem, options, start_unit, std::move(progress));
  }
  const double reach = 2 * std::max({std::abs(top), top - bottom, 1e-300});
  const std::vector<int> of = objective.epigraph_of;
  Problem e = problem;
  e.variables.push_back({"epigraph t of " + problem.metric_names[static_cast<size_t>(objective.metric)],
                         top - reach, top + reach, top, VariableScale::kLinear});
  e.metric_names.push_back("t");
  for (int k : of) e.metric_names.push_back(problem.metric_names[static_cast<size_t>(k)] + " - t");
  e.objectives = {Objective{static_cast<int>(m), false, {}}};
  for (size_t i = 0; i < of.size(); ++i) {
    Constraint c;
    c.metric = static_cast<int>(m + 1 + static_cast<Eigen::Index>(i));
    c.max = 0.0;
    c.scale = std::max(std::abs(top), top - bottom) > 0 ? std::max(std::abs(top), top - bottom) : 1.0;
    e.constraints.push_back(c);
  }
  const Eigen::Index extra = 1 + static_cast<Eigen::Index>(of.size());
  const auto extend = [&problem, of, n, m, extra](ProblemEvaluation v, double t) {
    v = internal::CheckedEvaluation(problem, std::move(v));
    Eigen::VectorXd metrics = Eigen::VectorXd::Constant(m + extra, NAN);
    if (v.metrics.size() == m) metrics.head(m) = v.metrics;
    if (v.ok) {
      metrics[m] = t;
      for (size_t i = 0; i < of.size(); ++i) metrics[m + 1 + static_cast<Eigen::Index>(i)] = v.metrics[of[i]] - t;
    }
    v.metrics = std::move(metrics);
    if (problem.supplies_jacobian) {
      Eigen::MatrixXd j = Eigen::MatrixXd::Constant(m + extra, n + 1, NAN);
      if (v.jacobian.rows() == m && v.jacobian.cols() == n) {
        j.topLeftCorner(m, n) = v.jacobian;
        j.col(n).head(m).setZero();
        j.row(m).setZero();
        j(m, n) = 1;
        for (size_t i = 0; i < of.size(); ++i) {
          const Eigen::Index r = m + 1 + static_cast<Eigen::Index>(i);
          j.row(r).head(n) = v.jacobian.row(of[i]);
          j(r, n) = -1;
        }
      }
      v.jacobian = std::move(j);
    }
    return v;
  };
  e.evaluate = [&problem, extend, n](const Eigen::VectorXd& xt) {
    return extend(internal::SafeEvaluate(problem, xt.head(n)), xt[n]);
  };
  e.evaluate_batch = [&problem, extend, n](const std::vector<Eigen::VectorXd>& xts) {
    std::vector<Eigen::VectorXd> xs;
    for (const Eigen::VectorXd& xt : xts) xs.push_back(xt.head(n));
    std::vector<ProblemEvaluation> out = EvaluateBatch(problem, xs);
    for (size_t i = 0; i < out.size(); ++i) out[i] = extend(std::move(out[i]), xts[i][n]);
    return out;
  };
  Eigen::VectorXd start(n + 1);
  start.head(n) = ToUnit(problem, x0);
  start[n] = 0.5;  // t = max f_k at the start design
  OptimizationResult r = OptimizeDirect(e, options, start, std::move(progress));
  // Back to the problem's own terms: its variables and metrics.
  if (r.x.size() == n + 1) {
    r.x.conservativeResize(n);
  }
  if (r.best.metrics.size() == m + extra) r.best.metrics.conservativeResize(m);
  if (r.best.jacobian.rows() == m + extra && r.best.jacobian.cols() == n + 1) {
    r.best.jacobian = Eigen::MatrixXd(r.best.jacobian.topLeftCorner(m, n));
  }
  // The objective history in the problem's terms: t bounds the max from above at every
  // feasible point, and equals it at the optimum.
  r.evaluations += 1;
  if (first.ok && r.best.ok) r.message += (r.message.empty() ? "" : "; ") + std::string("minimax by its epigraph form");
  return r;
}

}  // namespace

OptimizationResult Optimize(const Problem& problem, const OptimizerOptions& options,
                            const Eigen::VectorXd& start_unit, ProgressCallback progress) {
  if (const std::string error = CheckProblem(problem); !error.empty()) throw InputError(error);
  if (problem.objectives.size() == 1 && !problem.objectives.front().epigraph_of.empty() &&
      options.UsesGradient()) {
    return OptimizeEpigraph(problem, options, start_unit, std::move(progress));
  }
  return OptimizeDirect(problem, options, start_unit, std::move(progress));
}

namespace {

OptimizationResult OptimizeDirect(const Problem& problem, const OptimizerOptions& options,
                                  const Eigen::VectorXd& start_unit, ProgressCallback progress) {
  if (std::string why; !options.IsValid(&why)) {
    throw std::invalid_argument("OptimizerOptions: " + why);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(problem.variables.size());
  if (start_unit.size() != 0 && start_unit.size() != n) {
    std::ostringstream message;
    message << "start point has " << start_unit.size() << " entries, the problem has " << n
            << " variables";
    throw InputError(message.str());
  }
  const auto clock_start = std::chrono::steady_clock::now();

  std::vector<Eigen::VectorXd> starts;
  if (start_unit.size() == n) {
    starts.push_back(start_unit.cwiseMax(0.0).cwiseMin(1.0));
  } else {
    Eigen::VectorXd initial(n);
    for (Eigen::Index i = 0; i < n; ++i) initial[i] = problem.variables[i].initial;
    starts.push_back(ToUnit(problem, initial));
  }
  std::mt19937_64 random(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  while (static_cast<int>(starts.size()) < options.starts) {
    Eigen::VectorXd u(n);
    for (Eigen::Index i = 0; i < n; ++i) u[i] = uniform(random);
    starts.push_back(u);
  }

  const internal::OptimizerBackend& backend = internal::BackendOf(options);
  OptimizerOptions resolved = options;
  resolved.algorithm = backend.takes_algorithm() ? options.AlgorithmName() : "";
  const auto inequalities = internal::MakeInequalities(problem);
  std::unique_ptr<GradientProvider> gradient =
      options.gradient == GradientMethod::kExact && problem.supplies_jacobian
          ? MakeSuppliedGradient()
          : MakeCentralDifferenceGradient();
  OptimizationResult best;
  bool have_best = false;
  int evaluations = 0, failed = 0;
  std::vector<double> history;
  for (size_t s = 0; s < starts.size(); ++s) {
    // The budget is shared: each start gets an equal part of what is left.
    const int remaining = options.max_evaluations - evaluations;
    const int budget = remaining / static_cast<int>(starts.size() - s);
    if (budget < 1) break;
    OptimizerOptions run_options = resolved;
    run_options.max_evaluations = budget;
    if (options.max_time > 0) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
      if (elapsed >= options.max_time) break;
      run_options.max_time = (options.max_time - elapsed) / static_cast<double>(starts.size() - s);
    }
    internal::EvaluationTracker tracker(problem, run_options, budget, evaluations, progress);
    const internal::RunStatus status = backend.Run(tracker, *gradient, starts[s], run_options,
                                                   options.seed + static_cast<unsigned>(s));
    OptimizationResult run;
    tracker.FillResult(run);
    run.termination = status.termination;
    run.success = status.converged && tracker.found_feasible();
    if (run.message.empty()) run.message = status.message;
    if (options.verbose) {
      std::cerr << options.library << " start " << s + 1 << "/" << starts.size() << ": "
                << run.termination << ", " << run.evaluations << " evaluations ("
                << run.failed_evaluations << " failed)";
      if (run.best.ok) {
        std::cerr << ", objective "
                  << run.best.metrics[problem.objectives[0].metric];
      }
      std::cerr << (run.message.empty() ? "" : "; " + run.message) << "\n";
    }
    evaluations += run.evaluations;
    failed += run.failed_evaluations;
    // History continues over the starts as the best over all of them.
    for (double value : run.best_history) {
      const double previous = history.empty() ? NAN : history.back();
      if (std::isnan(previous)) {
        history.push_back(value);
      } else if (std::isnan(value)) {
        history.push_back(previous);
      } else {
        history.push_back(problem.objectives[0].maximize ? std::max(previous, value)
                                                         : std::min(previous, value));
      }
    }
    // Among runs reaching the same best, a converged one wins.
    if (!have_best || Better(problem, inequalities, options.constraint_tolerance, run, best) ||
        (run.success && !best.success && !Better(problem, inequalities,
                                                 options.constraint_tolerance, best, run))) {
      best = std::move(run);
      have_best = true;
    }
  }
  best.evaluations = evaluations;
  best.failed_evaluations = failed;
  best.best_history = std::move(history);
  best.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (best.success && best.message.empty()) {
    std::ostringstream message;
    message << options.library << (backend.takes_algorithm() ? " " + resolved.algorithm : "")
            << " converged (" << best.termination << ") after " << evaluations
            << " evaluations";
    best.message = message.str();
  }
  return best;
}

}  // namespace

}  // namespace halfcar
