#pragma once
// Analytic problems with known solutions for the optimizer tests.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optimization/problem.h"

namespace halfcar::testing {

inline Variable Linear(const std::string& name, double lower, double upper, double initial) {
  return Variable{name, lower, upper, initial, VariableScale::kLinear};
}

inline Variable Log(const std::string& name, double lower, double upper, double initial) {
  return Variable{name, lower, upper, initial, VariableScale::kLog};
}

// A problem whose metrics are f(x) for the given function.
inline Problem MakeProblem(std::vector<Variable> variables, std::vector<std::string> metrics,
                           std::function<Eigen::VectorXd(const Eigen::VectorXd&)> f) {
  Problem problem;
  problem.variables = std::move(variables);
  problem.metric_names = std::move(metrics);
  problem.objectives = {Objective{0, false, {}}};
  problem.evaluate = [f](const Eigen::VectorXd& x) {
    ProblemEvaluation evaluation;
    evaluation.ok = true;
    evaluation.metrics = f(x);
    return evaluation;
  };
  return problem;
}

// min (x0 - 2)^2 + (x1 - 1)^2  s.t.  x0 + x1 <= 2,  x0 - x1 >= -1 (inactive),  x in [-3, 3]^2.
// KKT point: the projection of (2, 1) on the half plane, (1.5, 0.5), objective 0.5,
// multiplier of the active constraint 1.
inline Problem ConstrainedQuadratic() {
  Problem problem = MakeProblem(
      {Linear("/x0", -3, 3, -2), Linear("/x1", -3, 3, -2.5)}, {"/f", "/sum", "/difference"},
      [](const Eigen::VectorXd& x) {
        return Eigen::Vector3d(std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2), x[0] + x[1],
                               x[0] - x[1]);
      });
  Constraint sum;
  sum.metric = 1;
  sum.max = 2;
  Constraint difference;
  difference.metric = 2;
  difference.min = -1;
  problem.constraints = {sum, difference};
  return problem;
}

// Bi-objective f1 = x0^2 + x1^2, f2 = (x0 - 2)^2 + x1^2 on [-1, 3] x [-1, 1]: Pareto set
// x1 = 0, x0 in [0, 2]; front f2 = (sqrt(f1) - 2)^2, f1 in [0, 4].
inline Problem TwoParabolas() {
  Problem problem = MakeProblem(
      {Linear("/x0", -1, 3, 2.6), Linear("/x1", -1, 1, 0.7)}, {"/f1", "/f2"},
      [](const Eigen::VectorXd& x) {
        return Eigen::Vector2d(x[0] * x[0] + x[1] * x[1],
                               (x[0] - 2) * (x[0] - 2) + x[1] * x[1]);
      });
  problem.objectives = {Objective{0, false, {}}, Objective{1, false, {}}};
  return problem;
}

inline double AnalyticFrontF2(double f1) { return std::pow(std::sqrt(f1) - 2, 2); }

// Hypervolume of the continuous front f2 = (sqrt f1 - 2)^2, f1 in [0, 4], below reference r,
// by composite Simpson quadrature of max(0, r2 - g(min(f1, 4))) over f1 in [0, r1].
inline double AnalyticFrontHypervolume(const Eigen::Vector2d& r) {
  const int intervals = 200000;
  auto height = [&](double a) {
    const double g = a <= 4 ? AnalyticFrontF2(a) : 0.0;
    return std::max(0.0, r[1] - g);
  };
  const double h = r[0] / intervals;
  double sum = height(0) + height(r[0]);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4 : 2) * height(i * h);
  return sum * h / 3;
}

}  // namespace halfcar::testing
