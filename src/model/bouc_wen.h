#pragma once
// Bouc–Wen hysteresis law, named as in the paper's eq. (9):
//   dz/dt = A v - beta |z|^n v - gamma |v| z |z|^(n-1),     v = d(stroke)/dt.
// Note: many sources swap the names beta and gamma; here gamma multiplies |v| z |z|^(n-1).
// The restoring force of a suspension spring is alpha k s + (1 - alpha) k z.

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

// dz/dt of the Bouc–Wen law for hysteretic displacement z [m] and stroke velocity v [m/s].
double BoucWenRate(const BoucWenParameters& p, double z, double v);

// Ultimate hysteretic displacement (dz/ds -> 0 on loading): z_u = (A / (beta + gamma))^(1/n).
// Returns +inf when beta + gamma <= 0 (no saturation).
double BoucWenUltimateDisplacement(const BoucWenParameters& p);

}  // namespace halfcar
