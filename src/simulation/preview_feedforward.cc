#include "simulation/preview_feedforward.h"

#include <complex>

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include "base/errors.h"
#include "numerics/modal_decomposition.h"

namespace halfcar {

PreviewFeedforward::PreviewFeedforward(const PreviewLqrGains& gains,
                                       const InputMatrix& road_matrix)
    : AcT_(gains.Ac.transpose()), preview_input_(gains.preview_input) {
  if (gains.active) {
    horizon_[0] = gains.front_horizon;
    horizon_[1] = gains.rear_previewed ? gains.rear_horizon : 0.0;
  }
  for (int i = 0; i < 2; ++i) {
    Sd_[i] = gains.active ? Eigen::VectorXd(gains.S * road_matrix.col(i))
                          : Eigen::VectorXd::Zero(state::kSize);
    decayed_Sd_[i] = horizon_[i] > 0 ? Eigen::VectorXd((AcT_ * horizon_[i]).exp() * Sd_[i])
                                     : Sd_[i];
  }
  if (!gains.active) return;
  // With Ac = V Lambda U (U = V^-1), Ac' + i w = U' (Lambda + i w) V', so
  //   r(w) = U' diag(1 / (lambda + i w)) V' (e^{i w T} e^{Ac' T} - I) S d
  //        = U' diag((e^{(lambda + i w) T} - 1) / (lambda + i w)) V' S d,
  // n terms per frequency instead of an n x n LU solve (which would be 20 % of sampling a
  // realization's inputs). A defective closed loop keeps the solve.
  try {
    const ModalDecomposition modes = Diagonalize(gains.Ac);
    lambda_ = modes.lambda;
    control_modes_ = preview_input_.cast<std::complex<double>>() * modes.U.transpose();
    for (int i = 0; i < 2; ++i) modal_Sd_[i] = modes.V.transpose() * Sd_[i].cast<std::complex<double>>();
    modal_ = true;
  } catch (const SolverError&) {
    modal_ = false;
  }
}

Eigen::VectorXcd PreviewFeedforward::PreviewSignal(int wheel, double w) const {
  using cd = std::complex<double>;
  const Eigen::Index n = AcT_.rows();
  if (!previewed(wheel)) return Eigen::VectorXcd::Zero(n);
  const Eigen::MatrixXcd shifted =
      AcT_.cast<cd>() + cd(0.0, w) * Eigen::MatrixXcd::Identity(n, n);
  const Eigen::VectorXcd rhs = decayed_Sd_[wheel].cast<cd>() * std::polar(1.0, w * horizon_[wheel]) -
                               Sd_[wheel].cast<cd>();
  return shifted.partialPivLu().solve(rhs);
}

Eigen::Vector2cd PreviewFeedforward::Control(int wheel, double w) const {
  using cd = std::complex<double>;
  if (!modal_ || !previewed(wheel)) return ControlBySolve(wheel, w);
  const double T = horizon_[wheel];
  Eigen::Vector2cd u = Eigen::Vector2cd::Zero();
  for (Eigen::Index k = 0; k < lambda_.size(); ++k) {
    const cd s = lambda_[k] + cd(0.0, w);
    // (e^{sT} - 1) / s, Re s < 0: expm1 keeps it accurate for |s T| << 1.
    const cd y = s * T;
    const cd phi = std::abs(y) < 1e-5 ? T * (1.0 + 0.5 * y * (1.0 + y / 3.0))
                                      : (std::exp(y) - 1.0) / s;
    u -= control_modes_.col(k) * (phi * modal_Sd_[wheel][k]);
  }
  return u;
}

Eigen::Vector2cd PreviewFeedforward::ControlBySolve(int wheel, double w) const {
  return -preview_input_.cast<std::complex<double>>() * PreviewSignal(wheel, w);
}

}  // namespace halfcar
