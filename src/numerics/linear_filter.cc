#include "numerics/linear_filter.h"

#include <cmath>

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

namespace halfcar {

std::complex<double> LinearFilter::Response(double omega) const {
  const Eigen::Index m = order();
  if (m == 0) return D;
  const Eigen::MatrixXcd shifted =
      std::complex<double>(0.0, omega) * Eigen::MatrixXcd::Identity(m, m) - A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = shifted.partialPivLu().solve(B.cast<std::complex<double>>());
  return (C.cast<std::complex<double>>() * x)(0) + D;
}

LinearFilter SecondOrderSection(double b2, double b1, double b0, double a1, double a0) {
  // Controllable form in (x1, x2) = (omega0 q, q'), q'' + a1 q' + a0 q = y:
  //   x1' = omega0 x2,  x2' = -omega0 x1 - a1 x2 + y,
  //   f = b2 y + (b1 - b2 a1) q' + (b0 - b2 a0) q.
  const double omega0 = std::sqrt(a0);
  LinearFilter s;
  s.A.resize(2, 2);
  s.A << 0.0, omega0, -omega0, -a1;
  s.B = Eigen::Vector2d(0.0, 1.0);
  s.C.resize(2);
  s.C << (b0 - b2 * a0) / omega0, b1 - b2 * a1;
  s.D = b2;
  return s;
}

LinearFilter Series(const LinearFilter& first, const LinearFilter& second) {
  const Eigen::Index m1 = first.order(), m2 = second.order();
  LinearFilter s;
  s.A = Eigen::MatrixXd::Zero(m1 + m2, m1 + m2);
  s.A.topLeftCorner(m1, m1) = first.A;
  s.A.bottomRightCorner(m2, m2) = second.A;
  s.A.bottomLeftCorner(m2, m1) = second.B * first.C;
  s.B.resize(m1 + m2);
  s.B << first.B, second.B * first.D;
  s.C.resize(m1 + m2);
  s.C << second.D * first.C, second.C;
  s.D = second.D * first.D;
  return s;
}

DiscreteFilter DiscretizeFirstOrderHold(const LinearFilter& f, double h) {
  // d/dt [w; y; s] = [[A, B, 0], [0, 0, 1], [0, 0, 0]] [w; y; s] with s = (y_{n+1} - y_n) / h.
  const Eigen::Index m = f.order();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m + 2, m + 2);
  M.topLeftCorner(m, m) = f.A * h;
  M.block(0, m, m, 1) = f.B * h;
  M(m, m + 1) = h;
  const Eigen::MatrixXd E = M.exp();
  DiscreteFilter d;
  d.Phi = E.topLeftCorner(m, m);
  d.Gamma0 = E.block(0, m, m, 1);
  d.Gamma1 = E.block(0, m + 1, m, 1) / h;
  d.C = f.C;
  d.D = f.D;
  d.h = h;
  return d;
}

}  // namespace halfcar
