#include "fitting/bouc_wen_fit.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <memory>
#include <sstream>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "fitting/initial_guess.h"
#include "fitting/loop_residual.h"
#include "base/errors.h"

namespace halfcar {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Below this reciprocal condition of the column-normalized Jacobian some combination of
// parameters moves the force by less than 1e-4 of what single parameters do: the data do
// not resolve it.
constexpr double kIllConditioned = 1e-4;

using LoopCost = ceres::AutoDiffCostFunction<LoopResidual, ceres::DYNAMIC, fit_parameter::kNumShared, 1>;
using ScaledLoopCost =
    ceres::AutoDiffCostFunction<ScaledLoopResidual, ceres::DYNAMIC, fit_parameter::kNumShared, 1>;

// One local solve: the parameter storage (scaled: physical = theta * scale) and the
// problem that points into it.
struct LocalSolve {
  SharedVector shared{};  // theta of the shared parameters
  std::vector<double> initial_z;  // theta of each loop's z(0)
  SharedVector scale{};
  std::vector<double> z0_scale;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<ceres::CostFunction*> costs;  // owned by problem
  ceres::Solver::Summary summary;
};

std::vector<int> FixedIndices(const FitOptions& o, const Gauge& gauge) {
  std::vector<int> fixed;
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    if (o.fixed[p] || p == gauge.parameter) fixed.push_back(p);
  }
  return fixed;
}

// Parameter scales: the inverse norms of the Jacobian columns at the start point, so every
// scaled column has unit norm there (a column that vanishes keeps scale 1).
void ChooseScales(const std::vector<LoopData>& loops, const SharedVector& start, double z0,
                  SharedVector* scale, std::vector<double>* z0_scale) {
  Eigen::Matrix<double, fit_parameter::kNumShared, 1> norm2 = Eigen::Matrix<double, fit_parameter::kNumShared, 1>::Zero();
  z0_scale->assign(loops.size(), 1.0);
  for (size_t l = 0; l < loops.size(); ++l) {
    auto* functor = new LoopResidual(loops[l]);
    LoopCost cost(functor, functor->num_residuals());
    const Eigen::Index m = static_cast<Eigen::Index>(loops[l].size());
    Eigen::Matrix<double, Eigen::Dynamic, fit_parameter::kNumShared, Eigen::RowMajor> js(m, fit_parameter::kNumShared);
    Eigen::VectorXd jz(m), r(m);
    const double* parameters[2] = {start.data(), &z0};
    double* jacobians[2] = {js.data(), jz.data()};
    if (!cost.Evaluate(parameters, r.data(), jacobians)) continue;
    norm2 += js.colwise().squaredNorm().transpose();
    const double n = jz.norm();
    if (std::isfinite(n) && n > 0) (*z0_scale)[l] = 1.0 / n;
  }
  for (int j = 0; j < fit_parameter::kNumShared; ++j) {
    const double n = std::sqrt(norm2[j]);
    (*scale)[j] = std::isfinite(n) && n > 0 ? 1.0 / n : 1.0;
  }
}

std::unique_ptr<LocalSolve> BuildProblem(const std::vector<LoopData>& loops, const FitOptions& o,
                                         const Gauge& gauge, const SharedVector& start) {
  auto s = std::make_unique<LocalSolve>();
  const double z0 = o.fixed_initial_z.value_or(0.0);
  ChooseScales(loops, start, z0, &s->scale, &s->z0_scale);
  for (int j = 0; j < fit_parameter::kNumShared; ++j) s->shared[j] = start[j] / s->scale[j];
  for (size_t l = 0; l < loops.size(); ++l) s->initial_z.push_back(z0 / s->z0_scale[l]);
  ceres::Problem::Options problem_options;
  s->problem = std::make_unique<ceres::Problem>(problem_options);
  for (size_t l = 0; l < loops.size(); ++l) {
    auto* functor = new ScaledLoopResidual(loops[l], s->scale, s->z0_scale[l], o.loss, o.loss_scale);
    auto* cost = new ScaledLoopCost(functor, functor->num_residuals());
    s->costs.push_back(cost);
    s->problem->AddResidualBlock(cost, nullptr, s->shared.data(), &s->initial_z[l]);
    if (o.fixed_initial_z) s->problem->SetParameterBlockConstant(&s->initial_z[l]);
  }
  const std::vector<int> fixed = FixedIndices(o, gauge);
  if (static_cast<int>(fixed.size()) == fit_parameter::kNumShared) {
    s->problem->SetParameterBlockConstant(s->shared.data());
  } else {
    if (!fixed.empty()) {
      s->problem->SetManifold(s->shared.data(), new ceres::SubsetManifold(fit_parameter::kNumShared, fixed));
    }
    for (int p = 0; p < fit_parameter::kNumShared; ++p) {
      if (std::find(fixed.begin(), fixed.end(), p) != fixed.end()) continue;
      if (std::isfinite(o.lower[p]))
        s->problem->SetParameterLowerBound(s->shared.data(), p, o.lower[p] / s->scale[p]);
      if (std::isfinite(o.upper[p]))
        s->problem->SetParameterUpperBound(s->shared.data(), p, o.upper[p] / s->scale[p]);
    }
  }
  return s;
}

SharedVector ImposeStart(const FitOptions& o, const Gauge& gauge, SharedVector p) {
  for (int i = 0; i < fit_parameter::kNumShared; ++i) {
    if (o.fixed[i]) p[i] = *o.fixed[i];
    else p[i] = std::min(std::max(p[i], o.lower[i]), o.upper[i]);
  }
  p[gauge.parameter] = gauge.value;
  return p;
}

// Dense Jacobian of all residuals at the solution with respect to the scaled parameters:
// columns = shared parameters, then the loops' initial z.
Eigen::MatrixXd FullJacobian(const LocalSolve& s, const std::vector<LoopData>& loops) {
  size_t total = 0;
  for (const auto& l : loops) total += l.size();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(total),
                                            fit_parameter::kNumShared + static_cast<Eigen::Index>(loops.size()));
  size_t row = 0;
  for (size_t l = 0; l < loops.size(); ++l) {
    const Eigen::Index m = static_cast<Eigen::Index>(loops[l].size());
    Eigen::Matrix<double, Eigen::Dynamic, fit_parameter::kNumShared, Eigen::RowMajor> js(m, fit_parameter::kNumShared);
    Eigen::VectorXd jz(m), r(m);
    const double* parameters[2] = {s.shared.data(), &s.initial_z[l]};
    double* jacobians[2] = {js.data(), jz.data()};
    s.costs[l]->Evaluate(parameters, r.data(), jacobians);
    J.block(static_cast<Eigen::Index>(row), 0, m, fit_parameter::kNumShared) = js;
    J.block(static_cast<Eigen::Index>(row), fit_parameter::kNumShared + static_cast<Eigen::Index>(l), m, 1) = jz;
    row += loops[l].size();
  }
  return J;
}

std::string Termination(const ceres::Solver::Summary& summary) {
  return ceres::TerminationTypeToString(summary.termination_type);
}

}  // namespace

std::vector<double> ModelForce(const LoopData& loop, const SharedVector& p, double initial_z) {
  LoopResidual residual(loop);
  std::vector<double> force(loop.size());
  residual(p.data(), &initial_z, force.data());
  for (size_t i = 0; i < loop.size(); ++i) force[i] += loop.force[i];
  return force;
}

FitResult FitBoucWen(const std::vector<LoopData>& loops, const FitOptions& options) {
  if (loops.empty()) throw InputError("fit: no loops to fit (expected at least one)");
  if (std::string why; !options.IsValid(&why)) throw std::invalid_argument("FitOptions: " + why);
  const Gauge gauge = ChooseGauge(options);
  const auto clock_start = std::chrono::steady_clock::now();

  // Starting points: the user's guess (completed from the best grid point) first, then the
  // best grid candidates.
  const int starts = std::max(1, options.starts);
  const std::vector<InitialCandidate> grid = GridInitialGuesses(loops, options, starts);
  std::vector<std::pair<std::string, SharedVector>> start_points;
  bool has_user_guess = false;
  for (const auto& v : options.initial) has_user_guess = has_user_guess || v.has_value();
  if (has_user_guess) {
    SharedVector p = grid.empty() ? SharedVector{} : grid.front().parameters;
    if (grid.empty()) {
      for (int i = 0; i < fit_parameter::kNumShared; ++i) p[i] = std::isfinite(options.lower[i]) ? options.lower[i] : 0.0;
    }
    for (int i = 0; i < fit_parameter::kNumShared; ++i) if (options.initial[i]) p[i] = *options.initial[i];
    start_points.emplace_back("initial", p);
  }
  for (size_t g = 0; g < grid.size() && static_cast<int>(start_points.size()) < starts; ++g) {
    start_points.emplace_back("grid " + std::to_string(g + 1), grid[g].parameters);
  }
  if (start_points.empty()) throw SolverError("fit: the grid initializer found no finite start");

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;

  FitResult result;
  std::unique_ptr<LocalSolve> best;
  for (const auto& [source, point] : start_points) {
    auto s = BuildProblem(loops, options, gauge, ImposeStart(options, gauge, point));
    ceres::Solve(solver_options, s->problem.get(), &s->summary);
    StartReport report{source, s->summary.initial_cost, s->summary.final_cost,
                       static_cast<int>(s->summary.iterations.size()) - 1, Termination(s->summary)};
    result.starts.push_back(report);
    result.total_iterations += std::max(report.iterations, 0);
    const bool usable = s->summary.termination_type != ceres::FAILURE &&
                        std::isfinite(s->summary.final_cost);
    if (usable && (!best || s->summary.final_cost < best->summary.final_cost)) best = std::move(s);
  }
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (!best) {
    throw SolverError("fit: every start failed (" + result.starts.front().termination +
                      "); check units of the columns or give an initial guess");
  }

  const LocalSolve& s = *best;
  for (int j = 0; j < fit_parameter::kNumShared; ++j) result.parameters[j] = s.shared[j] * s.scale[j];
  for (int j : FixedIndices(options, gauge)) {
    result.parameters[j] = j == gauge.parameter ? gauge.value : *options.fixed[j];  // exact
  }
  result.gauge = gauge;
  for (size_t l = 0; l < loops.size(); ++l) result.initial_z.push_back(s.initial_z[l] * s.z0_scale[l]);
  if (options.fixed_initial_z) result.initial_z.assign(loops.size(), *options.fixed_initial_z);
  result.initial_z_fixed = options.fixed_initial_z.has_value();
  result.brief_report = s.summary.BriefReport();
  result.termination = Termination(s.summary);
  result.converged = s.summary.termination_type == ceres::CONVERGENCE;
  result.iterations = static_cast<int>(s.summary.iterations.size()) - 1;
  if (s.summary.termination_type == ceres::NO_CONVERGENCE) {
    result.warnings.push_back("the solver stopped at its iteration limit (" +
                              std::to_string(options.max_iterations) + ") before converging");
  }

  // Fit quality.
  std::vector<double> all_measured, all_model;
  for (size_t l = 0; l < loops.size(); ++l) {
    result.model_force.push_back(ModelForce(loops[l], result.parameters, result.initial_z[l]));
    result.loop_quality.push_back(ComputeFitQuality(loops[l].force, result.model_force.back()));
    all_measured.insert(all_measured.end(), loops[l].force.begin(), loops[l].force.end());
    all_model.insert(all_model.end(), result.model_force.back().begin(), result.model_force.back().end());
  }
  result.overall = ComputeFitQuality(all_measured, all_model);

  // Estimated columns: free shared parameters, then free initial z.
  const std::vector<int> fixed = FixedIndices(options, gauge);
  std::vector<int> columns;
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    result.fixed[p] = std::find(fixed.begin(), fixed.end(), p) != fixed.end();
    if (!result.fixed[p]) {
      columns.push_back(p);
      result.estimated_names.push_back(ParamName(p));
    }
  }
  if (!result.initial_z_fixed) {
    for (size_t l = 0; l < loops.size(); ++l) {
      columns.push_back(fit_parameter::kNumShared + static_cast<int>(l));
      result.estimated_names.push_back("initial_z[" + std::to_string(l) + "]");
    }
  }
  const double dof = static_cast<double>(all_measured.size()) - static_cast<double>(columns.size());
  // From the (robustified) cost, so outliers a robust loss discounts do not inflate it.
  result.residual_sigma = dof > 0 ? std::sqrt(2.0 * s.summary.final_cost / dof) : kNaN;

  // Conditioning from the column-normalized Jacobian (eigenvalues of its Gram matrix).
  const int q = static_cast<int>(columns.size());
  result.std_errors.fill(kNaN);
  result.initial_z_std_error.assign(loops.size(), kNaN);
  if (q > 0) {
    const Eigen::MatrixXd J = FullJacobian(s, loops);
    Eigen::MatrixXd Jq(J.rows(), q);
    for (int j = 0; j < q; ++j) Jq.col(j) = J.col(columns[static_cast<size_t>(j)]);
    Eigen::VectorXd norms = Jq.colwise().norm().transpose();
    for (int j = 0; j < q; ++j) {
      if (!(norms[j] > 0)) {
        result.warnings.push_back("the data do not depend on " + result.estimated_names[static_cast<size_t>(j)] +
                                  " at all: fix it");
        norms[j] = 1.0;
      }
    }
    const Eigen::MatrixXd gram = (Jq * norms.cwiseInverse().asDiagonal()).transpose() *
                                 (Jq * norms.cwiseInverse().asDiagonal());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
    const double lmax = eig.eigenvalues().maxCoeff();
    const double lmin = std::max(eig.eigenvalues().minCoeff(), 0.0);
    result.reciprocal_condition = lmax > 0 ? std::sqrt(lmin / lmax) : 0.0;
    const Eigen::VectorXd weakest = eig.eigenvectors().col(0);

    // Covariance by Ceres, scaled by the residual variance (the residuals are unweighted).
    ceres::Covariance::Options cov_options;
    cov_options.algorithm_type = ceres::DENSE_SVD;
    cov_options.min_reciprocal_condition_number = 1e-14;
    ceres::Covariance covariance(cov_options);
    std::vector<const double*> blocks;
    if (static_cast<int>(fixed.size()) < fit_parameter::kNumShared) blocks.push_back(s.shared.data());
    if (!result.initial_z_fixed) for (const double& z : s.initial_z) blocks.push_back(&z);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (size_t a = 0; a < blocks.size(); ++a) {
      for (size_t b = a; b < blocks.size(); ++b) pairs.emplace_back(blocks[a], blocks[b]);
    }
    if (covariance.Compute(pairs, s.problem.get())) {
      // Assemble the ambient covariance of all columns, then select the estimated ones.
      const int dim = fit_parameter::kNumShared + static_cast<int>(loops.size());
      Eigen::MatrixXd full = Eigen::MatrixXd::Zero(dim, dim);
      auto offset = [&](const double* block) {
        return block == s.shared.data() ? 0 : fit_parameter::kNumShared + static_cast<int>(block - s.initial_z.data());
      };
      auto size = [&](const double* block) { return block == s.shared.data() ? fit_parameter::kNumShared : 1; };
      for (const auto& [a, b] : pairs) {
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(size(a), size(b));
        covariance.GetCovarianceBlock(a, b, block.data());
        full.block(offset(a), offset(b), size(a), size(b)) = block;
        full.block(offset(b), offset(a), size(b), size(a)) = block.transpose();
      }
      // Back to physical units: cov_p = diag(scale) cov_theta diag(scale).
      const double variance = result.residual_sigma * result.residual_sigma;
      auto column_scale = [&](int c) {
        return c < fit_parameter::kNumShared ? s.scale[c] : s.z0_scale[static_cast<size_t>(c - fit_parameter::kNumShared)];
      };
      Eigen::MatrixXd cov(q, q);
      for (int i = 0; i < q; ++i) {
        for (int j = 0; j < q; ++j) {
          const int ci = columns[static_cast<size_t>(i)], cj = columns[static_cast<size_t>(j)];
          cov(i, j) = variance * full(ci, cj) * column_scale(ci) * column_scale(cj);
        }
      }
      result.correlation.resize(q, q);
      for (int i = 0; i < q; ++i)
        for (int j = 0; j < q; ++j) result.correlation(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
      for (int i = 0; i < q; ++i) {
        const int c = columns[static_cast<size_t>(i)];
        if (c < fit_parameter::kNumShared) result.std_errors[c] = std::sqrt(cov(i, i));
        else result.initial_z_std_error[static_cast<size_t>(c - fit_parameter::kNumShared)] = std::sqrt(cov(i, i));
      }
      result.covariance_available = true;
    } else {
      result.warnings.push_back(
          "covariance not available: the Jacobian is rank deficient at the solution (some "
          "parameter combination is unresolved); fix a parameter");
    }
    // Unresolved: a nearly singular Jacobian, or a spring parameter known to no better than
    // half its value. The combination named is the Jacobian's weakest direction.
    std::string poorly;
    for (int p : {fit_parameter::kStiffness, fit_parameter::kAlpha, fit_parameter::kA, fit_parameter::kBeta, fit_parameter::kGamma, fit_parameter::kN}) {
      if (!result.fixed[p] && std::isfinite(result.std_errors[p]) &&
          result.std_errors[p] > 0.5 * std::abs(result.parameters[p])) {
        poorly += (poorly.empty() ? "" : ", ") + ParamName(p);
      }
    }
    if (result.reciprocal_condition < kIllConditioned || !poorly.empty()) {
      std::ostringstream combo;
      combo.precision(2);
      bool first = true;
      for (int j = 0; j < q; ++j) {
        if (std::abs(weakest[j]) < 0.2) continue;
        combo << (first ? (weakest[j] < 0 ? "-" : "") : (weakest[j] < 0 ? " - " : " + "))
              << std::abs(weakest[j]) << " " << result.estimated_names[static_cast<size_t>(j)];
        first = false;
      }
      std::ostringstream text;
      text.precision(3);
      text << "ill-conditioned: the data do not resolve the combination " << combo.str()
           << " (each parameter's change scaled by its force sensitivity; reciprocal condition "
           << result.reciprocal_condition << ")";
      if (!poorly.empty()) text << "; standard error above 50 % of the value: " << poorly;
      text << "; fix one of these parameters or add loops of larger amplitude";
      result.warnings.push_back(text.str());
    }
  }
  const BoucWenParameters law = BoucWenOf(result.parameters);
  if (law.beta + law.gamma < 0) {
    result.warnings.push_back(
        "beta + gamma < 0: the fitted law does not saturate; a design spec will reject it");
  }
  return result;
}

}  // namespace halfcar
