#pragma once
// Continuous Lyapunov equation, MATLAB's lyap(A, Q):   A X + X A' + Q = 0.
// Solved by the Bartels–Stewart method (SLICOT SB03MD, real Schur form of A).
#include <Eigen/Core>

namespace halfcar {

// A: n x n, Q: n x n symmetric. Returns the symmetric solution X. Throws SolverError when A
// has eigenvalues with lambda_i + lambda_j ~ 0 (the equation is singular or nearly so).
Eigen::MatrixXd Lyap(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q);

// Relative residual ||A X + X A' + Q||_F / (2 ||A X||_F + ||Q||_F).
double LyapunovRelativeResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace halfcar
