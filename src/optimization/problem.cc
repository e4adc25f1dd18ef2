#include "optimization/problem.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/errors.h"
#include "base/parallel_for.h"

namespace halfcar {
namespace {

void CheckSize(const Problem& problem, const Eigen::VectorXd& v, const char* what) {
  if (v.size() != static_cast<Eigen::Index>(problem.variables.size())) {
    std::ostringstream message;
    message << what << " has " << v.size() << " entries, the problem has "
            << problem.variables.size() << " variables";
    throw InputError(message.str());
  }
}

void CheckLogBounds(const Variable& variable) {
  if (variable.scale == VariableScale::kLog && !(variable.lower > 0)) {
    std::ostringstream message;
    message << "variable " << variable.name << ": log scale needs lower > 0, got "
            << variable.lower;
    throw InputError(message.str());
  }
}

}  // namespace

Eigen::VectorXd ToUnit(const Problem& problem, const Eigen::VectorXd& x) {
  CheckSize(problem, x, "physical point");
  Eigen::VectorXd u(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const Variable& v = problem.variables[i];
    if (v.scale == VariableScale::kLog) {
      CheckLogBounds(v);
      const double lo = std::log10(v.lower), hi = std::log10(v.upper);
      u[i] = (std::log10(x[i]) - lo) / (hi - lo);
    } else {
      u[i] = (x[i] - v.lower) / (v.upper - v.lower);
    }
  }
  return u;
}

Eigen::VectorXd FromUnit(const Problem& problem, const Eigen::VectorXd& u) {
  CheckSize(problem, u, "unit point");
  Eigen::VectorXd x(u.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const Variable& v = problem.variables[i];
    double value;
    if (v.scale == VariableScale::kLog) {
      CheckLogBounds(v);
      const double lo = std::log10(v.lower), hi = std::log10(v.upper);
      value = std::pow(10.0, lo + u[i] * (hi - lo));
    } else {
      value = v.lower + u[i] * (v.upper - v.lower);
    }
    // pow() may land an ulp outside the box at u = 0 or 1; the design must stay inside.
    if (u[i] >= 0 && u[i] <= 1) value = std::clamp(value, v.lower, v.upper);
    x[i] = value;
  }
  return x;
}

std::string CheckProblem(const Problem& problem) {
  std::ostringstream message;
  if (problem.variables.empty()) return "the problem has no variables";
  for (const Variable& v : problem.variables) {
    if (!std::isfinite(v.lower) || !std::isfinite(v.upper) || !(v.lower < v.upper)) {
      message << "variable " << v.name << ": bounds [" << v.lower << ", " << v.upper
              << "] must be finite with lower < upper";
      return message.str();
    }
    if (v.scale == VariableScale::kLog && !(v.lower > 0)) {
      message << "variable " << v.name << ": log scale needs lower > 0, got " << v.lower;
      return message.str();
    }
    if (!(v.initial >= v.lower && v.initial <= v.upper)) {
      message << "variable " << v.name << ": initial " << v.initial << " is outside ["
              << v.lower << ", " << v.upper << "]";
      return message.str();
    }
  }
  const int metrics = static_cast<int>(problem.metric_names.size());
  if (problem.objectives.empty()) return "the problem has no objective";
  for (const Objective& o : problem.objectives) {
    if (o.metric < 0 || o.metric >= metrics) {
      message << "objective metric index " << o.metric << " is outside [0, " << metrics << ")";
      return message.str();
    }
    for (int k : o.epigraph_of) {
      if (k < 0 || k >= metrics) {
        message << "objective epigraph metric index " << k << " is outside [0, " << metrics << ")";
        return message.str();
      }
    }
    if (!o.epigraph_of.empty() && o.maximize) return "an objective that is a max is minimized, not maximized";
  }
  for (const Constraint& c : problem.constraints) {
    if (c.metric < 0 || c.metric >= metrics) {
      message << "constraint metric index " << c.metric << " is outside [0, " << metrics
              << ")";
      return message.str();
    }
    const std::string& name = problem.metric_names[c.metric];
    if (!c.min && !c.max) return "constraint on " + name + " has neither min nor max";
    if ((c.min && !std::isfinite(*c.min)) || (c.max && !std::isfinite(*c.max)) ||
        (c.min && c.max && *c.min > *c.max)) {
      message << "constraint on " << name << ": needs finite min <= max, got min "
              << (c.min ? *c.min : NAN) << ", max " << (c.max ? *c.max : NAN);
      return message.str();
    }
    if (c.scale && !(*c.scale > 0 && std::isfinite(*c.scale))) {
      message << "constraint on " << name << ": scale " << *c.scale << " must be > 0";
      return message.str();
    }
  }
  if (!problem.evaluate) return "the problem has no evaluate function";
  return "";
}

Eigen::VectorXd UnitScale(const Problem& problem, const Eigen::VectorXd& x) {
  CheckSize(problem, x, "point");
  Eigen::VectorXd scale(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const Variable& v = problem.variables[static_cast<size_t>(i)];
    scale[i] = v.scale == VariableScale::kLog ? x[i] * std::log(10.0) * std::log10(v.upper / v.lower)
                                              : v.upper - v.lower;
  }
  return scale;
}

std::vector<ProblemEvaluation> EvaluateBatch(const Problem& problem,
                                             const std::vector<Eigen::VectorXd>& xs,
                                             int threads) {
  if (problem.evaluate_batch) return problem.evaluate_batch(xs);
  std::vector<ProblemEvaluation> results(xs.size());
  ParallelFor(static_cast<long>(xs.size()), threads, [&](long k) {
    try {
      results[k] = problem.evaluate(xs[k]);
    } catch (const std::exception& error) {
      results[k] = ProblemEvaluation{};
      results[k].reason = error.what();
    }
  });
  return results;
}

void RunIndependent(const Problem& problem, int count, const std::function<void(int)>& job) {
  if (problem.run_independent) {
    problem.run_independent(count, job);
    return;
  }
  for (int i = 0; i < count; ++i) job(i);
}

}  // namespace halfcar
