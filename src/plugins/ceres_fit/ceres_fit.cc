// The fit plugin: the Ceres solve behind fitting/fit_plugin_abi.h. Built as a loadable module
// (halfcar_ceres_fit.so) that only fitting/bouc_wen_fit.cc opens, on the first fit.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "fitting/bouc_wen_fit.h"
#include "fitting/fit_plugin_abi.h"
#include "fitting/initial_guess.h"
#include "fitting/loop_residual.h"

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

// Ceres records the start point as iteration 0.
int Iterations(const ceres::Solver::Summary& summary) {
  return static_cast<int>(summary.iterations.size()) - 1;
}

// A point to start a local solve from, named for the start reports.
struct StartPoint {
  std::string source;  // "initial" or "grid <rank>"
  SharedVector parameters{};
};

// The user's guess (completed from the best grid point) first, then the best grid
// candidates: options.starts points in all, at least one.
std::vector<StartPoint> ChooseStarts(const std::vector<LoopData>& loops, const FitOptions& options) {
  const int starts = std::max(1, options.starts);
  const std::vector<InitialCandidate> grid = GridInitialGuesses(loops, options, starts);
  std::vector<StartPoint> points;
  bool has_user_guess = false;
  for (const auto& v : options.initial) has_user_guess = has_user_guess || v.has_value();
  if (has_user_guess) {
    SharedVector p = grid.empty() ? SharedVector{} : grid.front().parameters;
    if (grid.empty()) {
      for (int i = 0; i < fit_parameter::kNumShared; ++i) p[i] = std::isfinite(options.lower[i]) ? options.lower[i] : 0.0;
    }
    for (int i = 0; i < fit_parameter::kNumShared; ++i) if (options.initial[i]) p[i] = *options.initial[i];
    points.push_back({"initial", p});
  }
  for (size_t g = 0; g < grid.size() && static_cast<int>(points.size()) < starts; ++g) {
    points.push_back({"grid " + std::to_string(g + 1), grid[g].parameters});
  }
  if (points.empty()) throw SolverError("fit: the grid initializer found no finite start");
  return points;
}

ceres::Solver::Options SolverOptions(const FitOptions& options) {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.num_threads = 1;
  // With bounds Ceres follows every trust-region step by a projected Armijo line search
  // whose cubic interpolation evaluates the Jacobian at each trial point: 37 % of a fit's
  // instructions, for steps the trust region then accepts or shrinks anyway. The bounds still
  // hold: Plus projects every step onto them.
  solver_options.max_num_line_search_step_size_iterations = 0;
  // gamma and n are correlated to 0.998 in a typical fit: a long, curved valley that
  // Levenberg–Marquardt follows with ratios of actual to predicted decrease near 0.7, so its
  // radius grows by 7 % a step. Non-monotonic steps (measured against a reference cost a few
  // steps back) let it cut across: 32/34 iterations instead of 41/42 for the example's two
  // starts, to the same minimum (final costs equal to 2e-14 relative).
  solver_options.use_nonmonotonic_steps = true;
  solver_options.logging_type = ceres::SILENT;
  return solver_options;
}

// One start solved: the local solve (problem, parameters, summary) and its report.
struct StartSolve {
  std::unique_ptr<LocalSolve> solve;
  StartReport report;
  bool usable = false;  // Ceres did not fail and the cost is finite
};

StartSolve SolveStart(const std::vector<LoopData>& loops, const FitOptions& options,
                      const Gauge& gauge, const StartPoint& start) {
  StartSolve out;
  out.solve = BuildProblem(loops, options, gauge, ImposeStart(options, gauge, start.parameters));
  const ceres::Solver::Summary& summary = out.solve->summary;
  ceres::Solve(SolverOptions(options), out.solve->problem.get(), &out.solve->summary);
  out.report = {start.source, summary.initial_cost, summary.final_cost, Iterations(summary),
                Termination(summary)};
  out.usable = summary.termination_type != ceres::FAILURE && std::isfinite(summary.final_cost);
  return out;
}

// The best solve in physical units.
struct Solution {
  SharedVector parameters{};
  std::vector<double> initial_z;  // [m] per loop
};

Solution PhysicalSolution(const LocalSolve& s, const FitOptions& options, const Gauge& gauge) {
  Solution out;
  for (int j = 0; j < fit_parameter::kNumShared; ++j) out.parameters[j] = s.shared[j] * s.scale[j];
  for (int j : FixedIndices(options, gauge)) {
    out.parameters[j] = j == gauge.parameter ? gauge.value : *options.fixed[j];  // exact
  }
  for (size_t l = 0; l < s.initial_z.size(); ++l) out.initial_z.push_back(s.initial_z[l] * s.z0_scale[l]);
  if (options.fixed_initial_z) out.initial_z.assign(s.initial_z.size(), *options.fixed_initial_z);
  return out;
}

struct Conditioning {
  double reciprocal = 0.0;          // sqrt(smallest / largest eigenvalue of the Gram matrix)
  Eigen::VectorXd weakest;          // eigenvector of the smallest eigenvalue
  std::vector<int> insensitive;     // columns that vanish
};

// From the column-normalized Jacobian `Jq` of the estimated columns (eigenvalues of its Gram
// matrix), so that units and scales do not enter.
Conditioning ConditioningOf(const Eigen::MatrixXd& Jq) {
  Conditioning out;
  Eigen::VectorXd norms = Jq.colwise().norm().transpose();
  for (int j = 0; j < static_cast<int>(Jq.cols()); ++j) {
    if (!(norms[j] > 0)) {
      out.insensitive.push_back(j);
      norms[j] = 1.0;
    }
  }
  const Eigen::MatrixXd gram = (Jq * norms.cwiseInverse().asDiagonal()).transpose() *
                               (Jq * norms.cwiseInverse().asDiagonal());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  const double lmax = eig.eigenvalues().maxCoeff();
  const double lmin = std::max(eig.eigenvalues().minCoeff(), 0.0);
  out.reciprocal = lmax > 0 ? std::sqrt(lmin / lmax) : 0.0;
  out.weakest = eig.eigenvectors().col(0);
  return out;
}

// Ceres' covariance of the scaled parameters for unit residual variance, over all columns
// (shared parameters, then each loop's initial z; zero where a block is not estimated).
// Empty when the Jacobian is rank deficient at the solution.
std::optional<Eigen::MatrixXd> ScaledCovariance(const LocalSolve& s, bool shared_free,
                                                bool initial_z_free) {
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance covariance(cov_options);
  std::vector<const double*> blocks;
  if (shared_free) blocks.push_back(s.shared.data());
  if (initial_z_free) for (const double& z : s.initial_z) blocks.push_back(&z);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t a = 0; a < blocks.size(); ++a) {
    for (size_t b = a; b < blocks.size(); ++b) pairs.emplace_back(blocks[a], blocks[b]);
  }
  if (!covariance.Compute(pairs, s.problem.get())) return std::nullopt;
  const int dim = fit_parameter::kNumShared + static_cast<int>(s.initial_z.size());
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
  return full;
}

// What the data say about the estimated parameters at the best solve.
struct Uncertainty {
  std::array<bool, fit_parameter::kNumShared> fixed{};
  std::vector<std::string> estimated_names;  // free shared parameters, then free initial z
  double residual_sigma = kNaN;
  SharedVector std_errors{};                 // NaN where fixed or unavailable
  std::vector<double> initial_z_std_error;
  Eigen::MatrixXd correlation;               // in the order of estimated_names
  bool covariance_available = false;
  double reciprocal_condition = 0.0;
  Eigen::VectorXd weakest;                   // weakest direction, in the order of estimated_names
  std::vector<std::string> insensitive;      // estimated parameters the force does not depend on
};

Uncertainty EstimateUncertainty(const LocalSolve& s, const std::vector<LoopData>& loops,
                                const FitOptions& options, const Gauge& gauge) {
  Uncertainty u;
  const bool initial_z_fixed = options.fixed_initial_z.has_value();
  // Estimated columns: free shared parameters, then free initial z.
  const std::vector<int> fixed = FixedIndices(options, gauge);
  std::vector<int> columns;
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    u.fixed[p] = std::find(fixed.begin(), fixed.end(), p) != fixed.end();
    if (!u.fixed[p]) {
      columns.push_back(p);
      u.estimated_names.push_back(ParamName(p));
    }
  }
  if (!initial_z_fixed) {
    for (size_t l = 0; l < loops.size(); ++l) {
      columns.push_back(fit_parameter::kNumShared + static_cast<int>(l));
      u.estimated_names.push_back("initial_z[" + std::to_string(l) + "]");
    }
  }
  size_t samples = 0;
  for (const auto& loop : loops) samples += loop.force.size();
  const double dof = static_cast<double>(samples) - static_cast<double>(columns.size());
  // From the (robustified) cost, so outliers a robust loss discounts do not inflate it.
  u.residual_sigma = dof > 0 ? std::sqrt(2.0 * s.summary.final_cost / dof) : kNaN;

  const int q = static_cast<int>(columns.size());
  u.std_errors.fill(kNaN);
  u.initial_z_std_error.assign(loops.size(), kNaN);
  if (q == 0) return u;
  const Eigen::MatrixXd J = FullJacobian(s, loops);
  Eigen::MatrixXd Jq(J.rows(), q);
  for (int j = 0; j < q; ++j) Jq.col(j) = J.col(columns[static_cast<size_t>(j)]);
  const Conditioning conditioning = ConditioningOf(Jq);
  u.reciprocal_condition = conditioning.reciprocal;
  u.weakest = conditioning.weakest;
  for (int j : conditioning.insensitive) u.insensitive.push_back(u.estimated_names[static_cast<size_t>(j)]);

  const std::optional<Eigen::MatrixXd> full =
      ScaledCovariance(s, static_cast<int>(fixed.size()) < fit_parameter::kNumShared, !initial_z_fixed);
  if (!full) return u;
  // Back to physical units, cov_p = diag(scale) cov_theta diag(scale), scaled by the
  // residual variance (the residuals are unweighted).
  const double variance = u.residual_sigma * u.residual_sigma;
  auto column_scale = [&](int c) {
    return c < fit_parameter::kNumShared ? s.scale[c] : s.z0_scale[static_cast<size_t>(c - fit_parameter::kNumShared)];
  };
  Eigen::MatrixXd cov(q, q);
  for (int i = 0; i < q; ++i) {
    for (int j = 0; j < q; ++j) {
      const int ci = columns[static_cast<size_t>(i)], cj = columns[static_cast<size_t>(j)];
      cov(i, j) = variance * (*full)(ci, cj) * column_scale(ci) * column_scale(cj);
    }
  }
  u.correlation.resize(q, q);
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < q; ++j) u.correlation(i, j) = cov(i, j) / std::sqrt(cov(i, i) * cov(j, j));
  for (int i = 0; i < q; ++i) {
    const int c = columns[static_cast<size_t>(i)];
    if (c < fit_parameter::kNumShared) u.std_errors[c] = std::sqrt(cov(i, i));
    else u.initial_z_std_error[static_cast<size_t>(c - fit_parameter::kNumShared)] = std::sqrt(cov(i, i));
  }
  u.covariance_available = true;
  return u;
}

// Unresolved: a nearly singular Jacobian, or a spring parameter known to no better than half
// its value. The combination named is the Jacobian's weakest direction.
std::optional<std::string> IllConditionedWarning(const SharedVector& parameters, const Uncertainty& u) {
  std::string poorly;
  for (int p : {fit_parameter::kStiffness, fit_parameter::kAlpha, fit_parameter::kA, fit_parameter::kBeta, fit_parameter::kGamma, fit_parameter::kN}) {
    if (!u.fixed[p] && std::isfinite(u.std_errors[p]) &&
        u.std_errors[p] > 0.5 * std::abs(parameters[p])) {
      poorly += (poorly.empty() ? "" : ", ") + ParamName(p);
    }
  }
  if (u.reciprocal_condition < kIllConditioned || !poorly.empty()) {
    std::ostringstream combo;
    combo.precision(2);
    bool first = true;
    for (int j = 0; j < static_cast<int>(u.weakest.size()); ++j) {
      if (std::abs(u.weakest[j]) < 0.2) continue;
      combo << (first ? (u.weakest[j] < 0 ? "-" : "") : (u.weakest[j] < 0 ? " - " : " + "))
            << std::abs(u.weakest[j]) << " " << u.estimated_names[static_cast<size_t>(j)];
      first = false;
    }
    std::ostringstream text;
    text.precision(3);
    text << "ill-conditioned: the data do not resolve the combination " << combo.str()
         << " (each parameter's change scaled by its force sensitivity; reciprocal condition "
         << u.reciprocal_condition << ")";
    if (!poorly.empty()) text << "; standard error above 50 % of the value: " << poorly;
    text << "; fix one of these parameters or add loops of larger amplitude";
    return text.str();
  }
  return std::nullopt;
}

// Fit quality per loop and overall, and the warnings: the solver's, then what the data do
// not resolve, then the fitted law's.
struct Diagnostics {
  std::vector<std::vector<double>> model_force;
  std::vector<FitQuality> loop_quality;
  FitQuality overall;
  std::vector<std::string> warnings;
};

Diagnostics Diagnose(const std::vector<LoopData>& loops, const Solution& solution,
                     const ceres::Solver::Summary& summary, const FitOptions& options,
                     const Uncertainty& u) {
  Diagnostics d;
  std::vector<double> all_measured, all_model;
  for (size_t l = 0; l < loops.size(); ++l) {
    d.model_force.push_back(ModelForce(loops[l], solution.parameters, solution.initial_z[l]));
    d.loop_quality.push_back(ComputeFitQuality(loops[l].force, d.model_force.back()));
    all_measured.insert(all_measured.end(), loops[l].force.begin(), loops[l].force.end());
    all_model.insert(all_model.end(), d.model_force.back().begin(), d.model_force.back().end());
  }
  d.overall = ComputeFitQuality(all_measured, all_model);

  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    d.warnings.push_back("the solver stopped at its iteration limit (" +
                         std::to_string(options.max_iterations) + ") before converging");
  }
  for (const std::string& name : u.insensitive) {
    d.warnings.push_back("the data do not depend on " + name + " at all: fix it");
  }
  if (!u.estimated_names.empty()) {
    if (!u.covariance_available) {
      d.warnings.push_back(
          "covariance not available: the Jacobian is rank deficient at the solution (some "
          "parameter combination is unresolved); fix a parameter");
    }
    if (auto warning = IllConditionedWarning(solution.parameters, u)) d.warnings.push_back(*warning);
  }
  const BoucWenParameters law = BoucWenOf(solution.parameters);
  if (law.beta + law.gamma < 0) {
    d.warnings.push_back(
        "beta + gamma < 0: the fitted law does not saturate; a design spec will reject it");
  }
  return d;
}

// FitBoucWen after its checks (fitting/bouc_wen_fit.cc).
FitResult Fit(const std::vector<LoopData>& loops, const FitOptions& options) {
  const Gauge gauge = ChooseGauge(options);
  const auto clock_start = std::chrono::steady_clock::now();

  FitResult result;
  std::unique_ptr<LocalSolve> best;
  // The starts are independent local solves: side by side on the machine's threads, then
  // taken in start order (the first of equal costs wins), so the result does not depend on
  // how many threads there were.
  const std::vector<StartPoint> starts = ChooseStarts(loops, options);
  std::vector<StartSolve> solves(starts.size());
  ParallelFor(static_cast<long>(starts.size()), 0, [&](long i) {
    solves[static_cast<size_t>(i)] = SolveStart(loops, options, gauge, starts[static_cast<size_t>(i)]);
  });
  for (StartSolve& solved : solves) {
    result.starts.push_back(solved.report);
    result.total_iterations += std::max(solved.report.iterations, 0);
    if (solved.usable && (!best || solved.solve->summary.final_cost < best->summary.final_cost)) {
      best = std::move(solved.solve);
    }
  }
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (!best) {
    throw SolverError("fit: every start failed (" + result.starts.front().termination +
                      "); check units of the columns or give an initial guess");
  }

  const LocalSolve& s = *best;
  Solution solution = PhysicalSolution(s, options, gauge);
  Uncertainty u = EstimateUncertainty(s, loops, options, gauge);
  Diagnostics d = Diagnose(loops, solution, s.summary, options, u);

  result.parameters = solution.parameters;
  result.gauge = gauge;
  result.initial_z = std::move(solution.initial_z);
  result.initial_z_fixed = options.fixed_initial_z.has_value();
  result.brief_report = s.summary.BriefReport();
  result.termination = Termination(s.summary);
  result.converged = s.summary.termination_type == ceres::CONVERGENCE;
  result.iterations = Iterations(s.summary);
  result.fixed = u.fixed;
  result.estimated_names = std::move(u.estimated_names);
  result.residual_sigma = u.residual_sigma;
  result.std_errors = u.std_errors;
  result.initial_z_std_error = std::move(u.initial_z_std_error);
  result.correlation = std::move(u.correlation);
  result.covariance_available = u.covariance_available;
  result.reciprocal_condition = u.reciprocal_condition;
  result.model_force = std::move(d.model_force);
  result.loop_quality = std::move(d.loop_quality);
  result.overall = d.overall;
  result.warnings = std::move(d.warnings);
  return result;
}


void CopyMessage(const char* text, char* out, std::size_t size) {
  if (out == nullptr || size == 0) return;
  const std::size_t n = std::min(std::strlen(text), size - 1);
  std::memcpy(out, text, n);
  out[n] = '\0';
}

}  // namespace
}  // namespace halfcar

extern "C" __attribute__((visibility("default"))) const char* halfcar_fit_abi(void) {
  static const std::string abi = halfcar::FitPluginAbi();
  return abi.c_str();
}

extern "C" __attribute__((visibility("default"))) int halfcar_fit_solve(
    const std::vector<halfcar::LoopData>* loops, const halfcar::FitOptions* options,
    halfcar::FitResult* result, int* reason, char* error, std::size_t error_size) {
  using halfcar::FitPluginStatus;
  try {
    *result = halfcar::Fit(*loops, *options);
    return static_cast<int>(FitPluginStatus::kOk);
  } catch (const halfcar::InputError& e) {
    halfcar::CopyMessage(e.what(), error, error_size);
    return static_cast<int>(FitPluginStatus::kInputError);
  } catch (const halfcar::SolverError& e) {
    halfcar::CopyMessage(e.what(), error, error_size);
    *reason = static_cast<int>(e.reason());
    return static_cast<int>(FitPluginStatus::kSolverError);
  } catch (const halfcar::InstallationError& e) {
    halfcar::CopyMessage(e.what(), error, error_size);
    return static_cast<int>(FitPluginStatus::kInstallationError);
  } catch (const std::invalid_argument& e) {
    halfcar::CopyMessage(e.what(), error, error_size);
    return static_cast<int>(FitPluginStatus::kInvalidArgument);
  } catch (const std::exception& e) {
    halfcar::CopyMessage(e.what(), error, error_size);
  } catch (...) {
    halfcar::CopyMessage("unknown exception", error, error_size);
  }
  return static_cast<int>(FitPluginStatus::kOtherError);
}
