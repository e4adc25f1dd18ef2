#include "numerics/modal_sensitivity.h"

#include <complex>

namespace halfcar {

ModalTangent DifferentiateModes(const ModalDecomposition& modes,
                                const Eigen::Ref<const Eigen::MatrixXd>& dA) {
  const Eigen::Index n = modes.lambda.size();
  const Eigen::MatrixXcd F = modes.U * (dA.cast<std::complex<double>>() * modes.V);
  ModalTangent t;
  t.dlambda = F.diagonal();
  Eigen::MatrixXcd C = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != k) C(j, k) = F(j, k) / (modes.lambda[k] - modes.lambda[j]);
    }
  }
  t.dV = modes.V * C;
  t.dU = -C * modes.U;
  return t;
}

Eigen::MatrixXd ModesAdjoint(const ModalDecomposition& modes,
                             const Eigen::Ref<const Eigen::VectorXcd>& lambda_bar,
                             const Eigen::Ref<const Eigen::MatrixXcd>& V_bar,
                             const Eigen::Ref<const Eigen::MatrixXcd>& U_bar) {
  const Eigen::Index n = modes.lambda.size();
  Eigen::MatrixXcd F = modes.V.adjoint() * V_bar - U_bar * modes.U.adjoint();
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index j = 0; j < n; ++j) {
      F(j, k) = j == k ? lambda_bar[k] : F(j, k) / std::conj(modes.lambda[k] - modes.lambda[j]);
    }
  }
  return (modes.U.adjoint() * F * modes.V.adjoint()).real();
}

}  // namespace halfcar
