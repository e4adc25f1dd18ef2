#pragma once
// First-order change of an eigen-decomposition A = V diag(lambda) U (U = V^-1, distinct
// eigenvalues) along a change dA of the matrix. With F = U dA V:
//   d lambda_k = F_kk,   dV = V C,   dU = -C U,   C_jk = F_jk / (lambda_k - lambda_j) (j != k),
// and C_kk = 0: each eigenvector's change is kept free of its own direction. Formulas built
// from V and U together (projections, Gramians) are invariant to that choice.
#include <Eigen/Core>

#include "numerics/modal_decomposition.h"

namespace halfcar {

struct ModalTangent {
  Eigen::VectorXcd dlambda;
  Eigen::MatrixXcd dV, dU;
};

ModalTangent DifferentiateModes(const ModalDecomposition& modes,
                                const Eigen::Ref<const Eigen::MatrixXd>& dA);

// The adjoint of DifferentiateModes: for a scalar J of the modes with gradient (lambda bar,
// V bar, U bar) in the inner product <X, Y> = Re sum conj(X) Y, the gradient A bar (real) with
// respect to the matrix, <A bar, dA> = <lambda bar, d lambda> + <V bar, dV> + <U bar, dU>:
//   C bar = V^H V bar - U bar U^H,  F bar_kk = lambda bar_k,
//   F bar_jk = C bar_jk / conj(lambda_k - lambda_j) (j != k),  A bar = Re(U^H F bar V^H).
Eigen::MatrixXd ModesAdjoint(const ModalDecomposition& modes,
                             const Eigen::Ref<const Eigen::VectorXcd>& lambda_bar,
                             const Eigen::Ref<const Eigen::MatrixXcd>& V_bar,
                             const Eigen::Ref<const Eigen::MatrixXcd>& U_bar);

}  // namespace halfcar
