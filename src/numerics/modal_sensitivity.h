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

}  // namespace halfcar
