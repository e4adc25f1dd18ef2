#pragma once
// Exact derivatives of the equivalent-linear solution with respect to design parameters
// (docs/method.md §9). At the converged fixed point theta = G(theta, p) of the coefficients
// theta = (C_f, K_f, C_r, K_r), implicit differentiation gives
//   (I - dG/dtheta) dtheta/dp = dG/dp,
// and every output y(theta, p) (rms values, performance index) changes by
//   dy/dp = dy/dp|theta + dy/dtheta dtheta/dp.
// The partial derivatives of the output covariance P come from one forward-mode pass per
// direction (the 4 coefficients and the P parameters) through the model, the Riccati equation
// (CareSensitivity), the preview controller and the spectral Gramians (StepResponseTangent),
// each pass giving the change of the whole output covariance. Those of the ISO-weighted body
// covariance W (3 x 3, response/ride_metrics.h) come from the adjoint of its augmented
// spectral route (FilteredGramianAdjoint): one backward pass for its six entries, contracted
// with every direction.
//
// A study reads a few scalars y_k = f_k(P, W, p) of the covariances: ComputeReducedSensitivity
// returns only their gradients, tr(Pbar_k' dP/dp) + tr(Wbar_k' dW/dp) for seeds
// Pbar_k = df_k/dP, Wbar_k = df_k/dW, by the forward mode or by the adjoint of the whole
// chain, whichever the counts make cheaper (docs/method.md §9, "Reduced gradients").
#include <vector>

#include <Eigen/Core>

#include "model/design_parameter.h"
#include "solver/statistical_linearization.h"

namespace halfcar {

struct SensitivityOptions {
  // Also d W / dp of the ISO-weighted body covariance (WeightedBodyCovariance). Off by
  // default: it doubles the pass's cost (bench/evaluate_bench BM_Sensitivity10).
  bool weighted_covariance = false;
};

struct DesignSensitivity {
  std::vector<DesignParameter> parameters;
  // d(C_f, K_f, C_r, K_r)/dp: 4 x P.
  Eigen::MatrixXd coefficients;
  // d E[o o'] / dp_j of the output covariance (output:: rows), one per parameter.
  std::vector<Eigen::MatrixXd> covariance;
  // d W / dp_j of the weighted body covariance W = WeightedBodyCovariance(...) (weighted::
  // rows: Wk heave, Wk pitch, We pitch), one per parameter; empty unless asked for.
  std::vector<Eigen::Matrix3d> weighted_covariance;
  // W itself at the solution, the bits WeightedBodyCovariance gives (zero unless asked for).
  Eigen::Matrix3d weighted_covariance_value = Eigen::Matrix3d::Zero();
  // d rms / dp: output::kCount x P; d(performance index)/dp: 1 x P (zero when passive).
  Eigen::MatrixXd rms;
  Eigen::RowVectorXd performance_index;
  // The fixed point's Jacobian dG/dtheta (4 x 4) at the solution: its spectral radius is the
  // plain iteration's rate; I - it must be invertible for the derivatives to exist.
  Eigen::Matrix4d fixed_point_jacobian;
};

// dG/dtheta of the fixed-point map at the coefficients that gave `model`, `gains` (and the
// closed loop's `closed_loop` modes) and the stroke covariance of (v_f, z_f, v_r, z_r) there:
// the 4 coefficient directions of the forward pass, state Gramians only. Newton's method on
// the fixed point uses it.
Eigen::Matrix4d FixedPointJacobian(const Design& design, const LinearHalfCar& model,
                                   const PreviewLqrGains& gains,
                                   const ModalDecomposition& closed_loop,
                                   const Eigen::Matrix4d& stroke_covariance);

// `solution` is SolveEquivalentLinearization(design, ...). Throws SolverError if I - dG/dtheta
// is singular (no locally unique fixed point, so no derivative).
DesignSensitivity ComputeDesignSensitivity(const Design& design,
                                           const EquivalentLinearSolution& solution,
                                           const std::vector<DesignParameter>& parameters,
                                           const SensitivityOptions& options = {});

// One scalar output y = f(P, W, p)'s partial derivatives with respect to the covariances it
// is computed from (P = E[o o'], output::kCount square; W the weighted body covariance): the
// seed of its gradient. Entries (a, b) and (b, a) both count: a symmetric seed with
// Pbar_ab = Pbar_ba = 1/2 reads P_ab once.
struct CovarianceSeed {
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(output::kCount, output::kCount);
  Eigen::Matrix3d weighted_covariance = Eigen::Matrix3d::Zero();
};

enum class SensitivityRoute {
  kAutomatic,  // the cheaper of the two for the counts of seeds and parameters
  kForward,    // a forward pass per direction (ComputeDesignSensitivity), then the seeds
  kAdjoint,    // a backward pass for the seeds, contracted with every direction
};
const char* ToString(SensitivityRoute route);

struct ReducedSensitivityOptions {
  SensitivityRoute route = SensitivityRoute::kAutomatic;
  // Also d(performance index)/dp (one seed more on the adjoint route).
  bool performance_index = false;
};

struct ReducedSensitivity {
  std::vector<DesignParameter> parameters;
  SensitivityRoute route = SensitivityRoute::kForward;  // the route taken
  // gradient(k, j) = tr(Pbar_k' dP/dp_j) + tr(Wbar_k' dW/dp_j): K x P. The seeds' explicit
  // dependence on p (df_k/dp at fixed P, W) is the caller's to add.
  Eigen::MatrixXd gradient;
  Eigen::MatrixXd coefficients;           // d(C_f, K_f, C_r, K_r)/dp: 4 x P
  Eigen::RowVectorXd performance_index;   // 1 x P; empty unless asked for (zero when passive)
  Eigen::Matrix4d fixed_point_jacobian;
};

// The gradients of y_k for the seeds, by `options.route`. Throws SolverError as
// ComputeDesignSensitivity; std::invalid_argument for a seed of the wrong size.
ReducedSensitivity ComputeReducedSensitivity(const Design& design,
                                             const EquivalentLinearSolution& solution,
                                             const std::vector<DesignParameter>& parameters,
                                             const std::vector<CovarianceSeed>& seeds,
                                             const ReducedSensitivityOptions& options = {});

// The route kAutomatic takes for K seeds (performance index included) and P parameters: the
// adjoint where its measured cost, a backward pass per seed and four for the fixed point, is
// below the forward mode's pass per direction (docs/method.md §9).
SensitivityRoute CheaperRoute(int seeds, int parameters);

}  // namespace halfcar
