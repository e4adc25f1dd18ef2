#pragma once
// Frequency response of the preview part of the control (docs/method.md §3). With the road
// velocity under wheel i known over [t, t + T_i],
//   r(t) = sum_i integral_0^{T_i} e^{Ac' s} S d_i w_i'(t + s) ds,    u_ff = -R^-1 G' r,
// and for w_i'(t) = e^{i w t}:
//   r = (Ac' + i w I)^-1 (e^{Ac' T_i} e^{i w T_i} - I) S d_i e^{i w t}.
// The road is a sum of cosines, so u_ff is one as well, with coefficients given by this
// response at each road frequency: exact, no quadrature of the preview integral, and the same
// operator the linear theory uses (an FIR filter over the previewed road in the time domain).
#include <Eigen/Core>

#include "control/preview_lqr.h"
#include "model/half_car_model.h"

namespace halfcar {

class PreviewFeedforward {
 public:
  // `road_matrix`: D (10 x 2), column i the state jump d_i of wheel i.
  PreviewFeedforward(const PreviewLqrGains& gains, const InputMatrix& road_matrix);

  // Whether wheel i (0 front, 1 rear) is previewed (active control and horizon > 0).
  bool previewed(int wheel) const { return horizon_[wheel] > 0; }
  double horizon(int wheel) const { return horizon_[wheel]; }  // [s] T_i, 0 if not previewed

  // r per unit road-velocity phasor under wheel i at angular frequency w [rad/s] (10).
  Eigen::VectorXcd PreviewSignal(int wheel, double w) const;
  // u_ff = -R^-1 G' r per unit road-velocity phasor under wheel i (2: front, rear force).
  // In the closed loop's modes when it has them (a sum of n terms; see the .cc), else as
  // PreviewSignal does, by an LU solve per frequency.
  Eigen::Vector2cd Control(int wheel, double w) const;
  // Whether Control takes the modal route (false for a passive or defective closed loop).
  bool uses_modes() const { return modal_; }
  // Control by the LU solve regardless (the cross-check of the modal route).
  Eigen::Vector2cd ControlBySolve(int wheel, double w) const;

 private:
  Eigen::MatrixXd AcT_;            // Ac'
  Eigen::MatrixXd preview_input_;  // R^-1 G'
  Eigen::VectorXd Sd_[2];          // S d_i
  Eigen::VectorXd decayed_Sd_[2];  // e^{Ac' T_i} S d_i
  double horizon_[2] = {0, 0};
  // Modal route: Ac = V diag(lambda) V^-1; control_modes_ = R^-1 G' V^-T (2 x n), and per
  // wheel modal_Sd_ = V' S d_i.
  bool modal_ = false;
  Eigen::VectorXcd lambda_;
  Eigen::MatrixXcd control_modes_;
  Eigen::VectorXcd modal_Sd_[2];
};

}  // namespace halfcar
