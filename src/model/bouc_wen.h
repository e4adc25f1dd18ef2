#pragma once
// Bouc–Wen hysteresis law, named as in the paper's eq. (9):
//   dz/dt = A v - beta |z|^n v - gamma |v| z |z|^(n-1),     v = d(stroke)/dt.
// Note: many sources swap the names beta and gamma; here gamma multiplies |v| z |z|^(n-1).
// The restoring force of a suspension spring is alpha k s + (1 - alpha) k z.

#include <cmath>

#include "numerics/lanes.h"

namespace halfcar {

struct BoucWenParameters {
  double A = 1.0;      // [-] slope of z against stroke at z = 0
  double beta = 0.5;   // [m^-n] weight of |z|^n v
  double gamma = 0.5;  // [m^-n] weight of |v| z |z|^(n-1)
  double n = 1.0;      // [-] smoothness exponent, in [1, kMaxBoucWenExponent]
};

// Largest exponent n the specs accept: beyond about 20 the law is a step for any practical
// z, and the Gaussian closure's moments (Gamma functions of n/2, |z|^n) leave the double
// range not far above n = 300.
inline constexpr double kMaxBoucWenExponent = 20.0;

// dz/dt of the Bouc–Wen law for hysteretic displacement z [m] and stroke velocity v [m/s];
// T = double, or Lanes (numerics/lanes.h) for four simulations at once, bit for bit as four
// doubles. Inline, with |z|^n by multiplication for n = 1, 2, 3, 4: a simulation evaluates it
// twice per RK4 stage, where the call and std::pow were an eighth of the integration. (x * x
// is pow's correctly rounded x^2; for n = 3, 4 the products differ from pow in the last bit.)
template <typename T>
HALFCAR_LANES_INLINE T BoucWenRate(const BoucWenParameters& p, const T& z, const T& v) {
  const T abs_z = Abs(z);
  // |z|^(n-1) z is written as |z|^n sgn(z) so that n = 1 needs no 0^0.
  T abs_z_n;
  if (p.n == 1.0) {
    abs_z_n = abs_z;
  } else if (p.n == 2.0) {
    abs_z_n = abs_z * abs_z;
  } else if (p.n == 3.0) {
    abs_z_n = abs_z * abs_z * abs_z;
  } else if (p.n == 4.0) {
    const T square = abs_z * abs_z;
    abs_z_n = square * square;
  } else {
    abs_z_n = Pow(abs_z, p.n);
  }
  return p.A * v - p.beta * abs_z_n * v - p.gamma * Abs(v) * abs_z_n * Sign(z);
}

// Ultimate hysteretic displacement (dz/ds -> 0 on loading): z_u = (A / (beta + gamma))^(1/n).
// Returns +inf when beta + gamma <= 0 (no saturation).
double BoucWenUltimateDisplacement(const BoucWenParameters& p);

}  // namespace halfcar
