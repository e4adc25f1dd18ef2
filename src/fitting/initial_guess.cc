#include "fitting/initial_guess.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "base/parallel_for.h"
#include "fitting/loop_residual.h"

namespace halfcar {

namespace {

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

void ImposeFixedAndBounds(const FitOptions& o, SharedVector* p) {
  for (int i = 0; i < fit_parameter::kNumShared; ++i) {
    if (o.fixed[i]) (*p)[i] = *o.fixed[i];
    else (*p)[i] = Clamp((*p)[i], o.lower[i], o.upper[i]);
  }
}

}  // namespace

std::vector<InitialCandidate> GridInitialGuesses(const std::vector<LoopData>& loops,
                                                 const FitOptions& options, int count) {
  std::vector<LoopResidual> models;
  models.reserve(loops.size());
  size_t total = 0;
  double amplitude = 0.0;
  for (const auto& loop : loops) {
    models.emplace_back(loop);
    total += loop.size();
    const auto [lo, hi] = std::minmax_element(loop.displacement.begin(), loop.displacement.end());
    amplitude = std::max(amplitude, 0.5 * (*hi - *lo));
  }
  const Gauge gauge = ChooseGauge(options);
  const double A = gauge.parameter == fit_parameter::kA ? gauge.value : (options.fixed[fit_parameter::kA] ? *options.fixed[fit_parameter::kA] : 1.0);
  const double z0 = options.fixed_initial_z.value_or(0.0);

  std::vector<double> n_values;
  if (options.fixed[fit_parameter::kN]) n_values = {*options.fixed[fit_parameter::kN]};
  else {
    for (double n : {1.0, 2.0, 3.0}) n_values.push_back(Clamp(n, options.lower[fit_parameter::kN], options.upper[fit_parameter::kN]));
    std::sort(n_values.begin(), n_values.end());
    n_values.erase(std::unique(n_values.begin(), n_values.end()), n_values.end());
  }

  struct Shape {
    double zu_rel, ratio, n;
  };
  std::vector<Shape> shapes;
  for (double zu_rel : {0.03, 0.1, 0.3, 1.0, 3.0}) {
    for (double ratio : {0.1, 0.3, 0.5, 0.7, 0.9, 1.3}) {
      for (double n : n_values) shapes.push_back({zu_rel, ratio, n});
    }
  }
  // Each shape is an independent integration of z along every loop (most of a fit's set-up
  // time): side by side on the machine's threads, each into its own slot, so the candidates
  // and their order do not depend on the thread count.
  std::vector<std::optional<InitialCandidate>> slots(shapes.size());
  ParallelFor(static_cast<long>(shapes.size()), 0, [&](long s) {
    const Shape& shape = shapes[static_cast<size_t>(s)];
    const double zu_rel = shape.zu_rel, ratio = shape.ratio, n = shape.n;
    // Force columns: x, z, v, 1. Fixed damping / offset move to the left-hand side.
    Eigen::VectorXd rhs(total);
    Eigen::MatrixXd columns(total, 4);
    SharedVector p{};
    const double saturation = A / std::pow(zu_rel * amplitude, n);  // beta + gamma
    p[fit_parameter::kA] = A;
    p[fit_parameter::kN] = n;
    p[fit_parameter::kGamma] = ratio * saturation;
    p[fit_parameter::kBeta] = (1.0 - ratio) * saturation;
    if (options.fixed[fit_parameter::kBeta]) p[fit_parameter::kBeta] = *options.fixed[fit_parameter::kBeta];
    if (options.fixed[fit_parameter::kGamma]) p[fit_parameter::kGamma] = *options.fixed[fit_parameter::kGamma];
    size_t row = 0;
    bool finite = true;
    for (size_t l = 0; l < loops.size(); ++l) {
      const std::vector<double> z = models[l].Trajectory(p, z0);
      const auto& v = models[l].sample_velocity();
      for (size_t i = 0; i < loops[l].size(); ++i, ++row) {
        finite = finite && std::isfinite(z[i]);
        columns.row(row) << loops[l].displacement[i], z[i], v[i], 1.0;
        rhs[row] = loops[l].force[i];
      }
    }
    if (!finite) return;
    Eigen::VectorXd b = rhs;
    std::vector<int> unknown = {0, 1};
    if (options.fixed[fit_parameter::kDamping]) b -= *options.fixed[fit_parameter::kDamping] * columns.col(2);
    else unknown.push_back(2);
    if (options.fixed[fit_parameter::kForceOffset]) b -= *options.fixed[fit_parameter::kForceOffset] * columns.col(3);
    else unknown.push_back(3);
    Eigen::MatrixXd M(total, unknown.size());
    for (size_t j = 0; j < unknown.size(); ++j) M.col(j) = columns.col(unknown[j]);
    // Column scaling keeps the normal equations well conditioned (x ~ mm, 1 ~ 1).
    Eigen::VectorXd scale = M.colwise().norm().transpose();
    for (int j = 0; j < scale.size(); ++j) if (!(scale[j] > 0)) scale[j] = 1.0;
    const Eigen::MatrixXd Ms = M * scale.cwiseInverse().asDiagonal();
    const Eigen::VectorXd coef = Ms.colPivHouseholderQr().solve(b).cwiseQuotient(scale);
    double coefficients[4] = {0, 0, options.fixed[fit_parameter::kDamping].value_or(0.0),
                              options.fixed[fit_parameter::kForceOffset].value_or(0.0)};
    for (size_t j = 0; j < unknown.size(); ++j) coefficients[unknown[j]] = coef[j];
    const double elastic = std::max(coefficients[0], 0.0);
    const double hysteretic = std::max(coefficients[1], 0.0);
    p[fit_parameter::kStiffness] = std::max(elastic + hysteretic, 1e-12);
    p[fit_parameter::kAlpha] = elastic / p[fit_parameter::kStiffness];
    p[fit_parameter::kDamping] = coefficients[2];
    p[fit_parameter::kForceOffset] = coefficients[3];
    ImposeFixedAndBounds(options, &p);
    const Eigen::VectorXd fitted = p[fit_parameter::kAlpha] * p[fit_parameter::kStiffness] * columns.col(0) +
                                   (1 - p[fit_parameter::kAlpha]) * p[fit_parameter::kStiffness] * columns.col(1) +
                                   p[fit_parameter::kDamping] * columns.col(2) +
                                   p[fit_parameter::kForceOffset] * columns.col(3);
    const double cost = 0.5 * (fitted - rhs).squaredNorm();
    if (std::isfinite(cost)) slots[static_cast<size_t>(s)] = InitialCandidate{p, cost};
  });
  std::vector<InitialCandidate> candidates;
  for (auto& slot : slots) {
    if (slot) candidates.push_back(*slot);
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.cost < b.cost; });
  if (static_cast<int>(candidates.size()) > count) candidates.resize(static_cast<size_t>(count));
  return candidates;
}

}  // namespace halfcar
