#pragma once
// Exact derivatives of the equivalent-linear solution with respect to design parameters
// (docs/method.md §9). At the converged fixed point theta = G(theta, p) of the coefficients
// theta = (C_f, K_f, C_r, K_r), implicit differentiation gives
//   (I - dG/dtheta) dtheta/dp = dG/dp,
// and every output y(theta, p) (rms values, performance index) changes by
//   dy/dp = dy/dp|theta + dy/dtheta dtheta/dp.
// All partial derivatives come from one forward-mode pass per direction (the 4 coefficients
// and the P parameters) through the model, the Riccati equation (CareSensitivity), the
// preview controller and the spectral Gramians (DifferentiateStepResponseGramians), each pass
// giving the change of the whole output covariance. Forward rather than adjoint because the
// outputs (dozens of metrics, all wanted together by a study) outnumber the parameters a
// gradient needs; the 4 coefficient directions are shared by every parameter.
#include <vector>

#include <Eigen/Core>

#include "model/design_parameter.h"
#include "solver/statistical_linearization.h"

namespace halfcar {

struct DesignSensitivity {
  std::vector<DesignParameter> parameters;
  // d(C_f, K_f, C_r, K_r)/dp: 4 x P.
  Eigen::MatrixXd coefficients;
  // d E[o o'] / dp_j of the output covariance (output:: rows), one per parameter.
  std::vector<Eigen::MatrixXd> covariance;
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
                                           const std::vector<DesignParameter>& parameters);

}  // namespace halfcar
