#include "simulation/preview_feedforward.h"

#include <complex>

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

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
  return -preview_input_.cast<std::complex<double>>() * PreviewSignal(wheel, w);
}

}  // namespace halfcar
