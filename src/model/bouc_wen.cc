#include "model/bouc_wen.h"

#include <cmath>
#include <limits>

namespace halfcar {

double BoucWenRate(const BoucWenParameters& p, double z, double v) {
  const double abs_z = std::abs(z);
  // |z|^(n-1) z is written as |z|^n sgn(z) so that n = 1 needs no 0^0.
  const double abs_z_n = p.n == 1.0 ? abs_z : std::pow(abs_z, p.n);
  const double sign_z = (z > 0.0) - (z < 0.0);
  return p.A * v - p.beta * abs_z_n * v - p.gamma * std::abs(v) * abs_z_n * sign_z;
}

double BoucWenUltimateDisplacement(const BoucWenParameters& p) {
  const double s = p.beta + p.gamma;
  if (!(s > 0.0)) return std::numeric_limits<double>::infinity();
  return std::pow(p.A / s, 1.0 / p.n);
}

}  // namespace halfcar
