#include "optimization/output_space_mapping.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace halfcar {

namespace {

// The model corrected by `bias` (added to every metric; the Jacobian is the model's).
Problem Corrected(const Problem& problem, const Eigen::VectorXd& bias) {
  Problem p = problem;
  const auto add = [bias](ProblemEvaluation e) {
    if (e.ok && e.metrics.size() == bias.size()) e.metrics += bias;
    return e;
  };
  p.evaluate = [evaluate = problem.evaluate, add](const Eigen::VectorXd& x) { return add(evaluate(x)); };
  if (problem.evaluate_batch) {
    p.evaluate_batch = [batch = problem.evaluate_batch, add](const std::vector<Eigen::VectorXd>& xs) {
      std::vector<ProblemEvaluation> out = batch(xs);
      for (ProblemEvaluation& e : out) e = add(std::move(e));
      return out;
    };
  }
  return p;
}

double Sense(const Problem& problem) { return problem.objectives[0].maximize ? -1.0 : 1.0; }

std::string Digits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

}  // namespace

ProblemEvaluation MappingIterate::Combined() const {
  ProblemEvaluation e = model;
  if (!truth.ok || !e.ok) return e;
  for (Eigen::Index i = 0; i < e.metrics.size() && i < truth.metrics.size(); ++i) {
    if (std::isfinite(truth.metrics[i])) e.metrics[i] = truth.metrics[i];
  }
  return e;
}

MappingResult CorrectByOutputSpaceMapping(const Problem& problem, const OptimizerOptions& options,
                                          const OptimizationResult& start,
                                          const TruthFunction& truth, int max_iterations,
                                          const std::function<void(int)>& progress) {
  MappingResult out;
  const int objective = problem.objectives[0].metric;
  const Eigen::Index metrics = static_cast<Eigen::Index>(problem.metric_names.size());
  MappingIterate first;
  first.x = start.x;
  first.model = start.best;
  first.bias = Eigen::VectorXd::Zero(metrics);
  first.optimization = start;
  if (start.x.size() != static_cast<Eigen::Index>(problem.variables.size()) || !start.best.ok) {
    // Nothing to correct from: no truth is asked for.
    first.truth.reason = "the optimization found no design to start from";
    out.iterates.push_back(std::move(first));
    out.message = "not corrected: the optimization found no design to start from (" + start.message + ")";
    return out;
  }
  first.truth = truth(start.x);
  if (progress) progress(0);
  out.iterates.push_back(std::move(first));
  if (!out.iterates.front().truth.ok) {
    out.message = "not corrected: the Monte Carlo check of the linear optimum failed: " +
                  out.iterates.front().truth.reason;
    return out;
  }
  // Whether the truth's values changed from iterate a to b by no more than their errors.
  const auto settled = [&](const MappingIterate& a, const MappingIterate& b) {
    const auto within = [&](Eigen::Index i) {
      const double change = std::abs(b.truth.metrics[i] - a.truth.metrics[i]);
      const double error = b.truth.standard_error.size() > i ? b.truth.standard_error[i] : 0.0;
      return change <= error || change <= 1e-12 * std::max(1.0, std::abs(b.truth.metrics[i]));
    };
    if (std::isfinite(b.truth.metrics[objective]) && std::isfinite(a.truth.metrics[objective])) {
      return within(objective);
    }
    for (Eigen::Index i = 0; i < b.truth.metrics.size(); ++i) {
      if (std::isfinite(b.truth.metrics[i]) && std::isfinite(a.truth.metrics[i]) && !within(i)) return false;
    }
    return true;
  };
  std::string ended;
  for (int k = 1; k <= max_iterations; ++k) {
    const MappingIterate& last = out.iterates.back();
    Eigen::VectorXd bias = Eigen::VectorXd::Zero(metrics);
    for (Eigen::Index i = 0; i < metrics; ++i) {
      const double t = last.truth.metrics[i], m = last.model.metrics[i];
      if (std::isfinite(t) && std::isfinite(m)) bias[i] = t - m;
    }
    MappingIterate next;
    next.bias = bias;
    next.optimization = Optimize(Corrected(problem, bias), options, ToUnit(problem, last.x));
    if (next.optimization.x.size() != static_cast<Eigen::Index>(problem.variables.size()) ||
        !next.optimization.best.ok) {
      ended = "the corrected optimization " + std::to_string(k) + " found no design (" +
              next.optimization.message + ")";
      break;
    }
    next.x = next.optimization.x;
    next.model = next.optimization.best;
    next.model.metrics -= bias;  // the model's own values
    next.truth = truth(next.x);
    if (progress) progress(k);
    if (!next.truth.ok) {
      // Kept as a row (its design and why), never chosen.
      ended = "the Monte Carlo check of corrected optimum " + std::to_string(k) + " failed: " + next.truth.reason;
      out.iterates.push_back(std::move(next));
      break;
    }
    const bool done = settled(out.iterates.back(), next);
    out.iterates.push_back(std::move(next));
    if (done) {
      out.settled = true;
      break;
    }
  }
  // The iterate the truth confirms best.
  const double tolerance = options.constraint_tolerance;
  const int last = static_cast<int>(out.iterates.size()) - 1;
  // Only iterates the truth has seen can be chosen.
  const auto seen = [&](int i) { return out.iterates[static_cast<size_t>(i)].truth.ok; };
  const auto feasible = [&](int i) {
    return seen(i) && IsFeasible(problem, out.iterates[static_cast<size_t>(i)].Combined(), tolerance);
  };
  const auto value = [&](int i) {
    return Sense(problem) * out.iterates[static_cast<size_t>(i)].Combined().metrics[objective];
  };
  if (out.settled && feasible(last)) {
    out.chosen = last;
  } else {
    int best = -1;
    for (int i = 0; i <= last; ++i) {
      if (feasible(i) && (best < 0 || value(i) < value(best))) best = i;
    }
    if (best < 0) {
      best = 0;
      for (int i = 1; i <= last; ++i) {
        if (seen(i) && ConstraintViolation(problem, out.iterates[static_cast<size_t>(i)].Combined()) <
            ConstraintViolation(problem, out.iterates[static_cast<size_t>(best)].Combined())) {
          best = i;
        }
      }
    }
    out.chosen = best;
  }
  const MappingIterate& c = out.iterates[static_cast<size_t>(out.chosen)];
  const std::string simulated = std::isfinite(c.truth.metrics[objective])
                                    ? "; its simulated objective " + Digits(c.truth.metrics[objective])
                                    : "";
  if (out.settled) {
    out.message = "settled after " + std::to_string(last) + " corrected optimization" +
                  (last == 1 ? "" : "s") + ": the simulated values changed by less than their "
                  "standard errors; iterate " + std::to_string(out.chosen) + " kept" + simulated;
  } else {
    out.message = "did not settle" +
                  (ended.empty() ? " in " + std::to_string(max_iterations) + " corrected optimizations" : ": " + ended) +
                  "; the best simulated design kept (iterate " + std::to_string(out.chosen) + simulated + ")";
  }
  if (!feasible(out.chosen)) out.message += "; it does not meet the constraints in simulation";
  return out;
}

}  // namespace halfcar
