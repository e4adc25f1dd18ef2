#pragma once
// Statistical (equivalent) linearization of the Bouc–Wen law under a jointly Gaussian
// stroke velocity v and hysteretic displacement z:
//   dz/dt = g(v, z) ~ C v + K z,   C = E[dg/dv],  K = E[dg/dz]
// (Atalik–Utku; minimizes the mean square error for Gaussian (v, z)). Closed forms are the
// paper's eqs. (13)-(18) with two corrections (docs/method.md §2): the first term of g3 is
// divided by n, and l = atan2(sqrt(1 - rho^2), rho) so that rho < 0 works.
#include <Eigen/Core>

#include "model/bouc_wen.h"
#include "model/half_car_model.h"

namespace halfcar {

struct GaussianStrokeStatistics {
  double velocity_std = 0;  // [m/s] sigma_v of the stroke velocity
  double z_std = 0;         // [m] sigma_z of the hysteretic displacement
  double correlation = 0;   // [-] rho = E[v z] / (sigma_v sigma_z), in [-1, 1]
};

// Equivalent (C, K) for any n >= 1. sigma_z = 0 is allowed (the limit).
LinearizedHysteresis LinearizeBoucWen(const BoucWenParameters& p,
                                      const GaussianStrokeStatistics& s);

// Partial derivatives of (C, K) = LinearizeBoucWen(p, s), in closed form for any n >= 1
// (the n-derivative of F_s is the integral 2 * integral_l^{pi/2} sin^n ln(sin) d theta, by
// Gauss–Legendre quadrature).
struct LinearizationJacobian {
  Eigen::Matrix<double, 2, 3> statistics;  // rows C, K; columns sigma_v, sigma_z, rho
  Eigen::Matrix<double, 2, 4> law;         // rows C, K; columns A, beta, gamma, n
};
LinearizationJacobian LinearizeBoucWenJacobian(const BoucWenParameters& p,
                                               const GaussianStrokeStatistics& s);

// F_s = 2 * integral_l^{pi/2} sin^n(theta) d theta with l = atan2(sqrt(1 - rho^2), rho),
// via the regularized incomplete beta function: F_s = sgn(rho) B((n+1)/2, 1/2) I_{rho^2}(1/2, (n+1)/2).
double BoucWenSineIntegral(double n, double rho);

}  // namespace halfcar
