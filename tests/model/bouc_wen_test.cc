#include "model/bouc_wen.h"

#include <cmath>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(BoucWen, RateMatchesTheLawTermByTerm) {
  const BoucWenParameters p{1.5, 0.7, 0.3, 1.7};
  for (double z : {-0.02, -1e-3, 0.0, 4e-3, 0.03}) {
    for (double v : {-0.4, 0.0, 0.25}) {
      const double expected = p.A * v - p.beta * std::pow(std::abs(z), p.n) * v -
                              p.gamma * std::abs(v) * z * std::pow(std::abs(z), p.n - 1);
      EXPECT_NEAR(BoucWenRate(p, z, v), expected, 1e-14) << z << " " << v;
    }
  }
}

// The integer exponents taken by multiplication against the law with std::pow, and an
// exponent next to each (the general route) against the same.
TEST(BoucWen, IntegerExponentsMatchThePowerLaw) {
  for (double n : {1.0, 2.0, 3.0, 4.0, 2.0000001, 3.5}) {
    const BoucWenParameters p{1.2, 40.0, 90.0, n};
    for (double z : {-0.02, -1e-3, 0.0, 4e-3, 0.03}) {
      for (double v : {-0.4, 0.0, 0.25}) {
        const double zn = std::pow(std::abs(z), n);
        const double expected = p.A * v - p.beta * zn * v - p.gamma * std::abs(v) * zn * ((z > 0) - (z < 0));
        EXPECT_NEAR(BoucWenRate(p, z, v), expected, 4e-16 * (std::abs(p.A * v) + p.beta * zn * std::abs(v) + p.gamma * std::abs(v) * zn))
            << n << " " << z << " " << v;
      }
    }
  }
}

TEST(BoucWen, SaturatesAtUltimateDisplacementOnLoading) {
  const BoucWenParameters p{1.5, 0.5, 0.5, 2.0};
  const double zu = BoucWenUltimateDisplacement(p);
  EXPECT_NEAR(zu, std::sqrt(1.5), 1e-14);
  // Loading (v > 0, z > 0): dz/dt = v (A - (beta + gamma) z^n) = 0 at z_u.
  EXPECT_NEAR(BoucWenRate(p, zu, 0.3), 0.0, 1e-12);
  // Integrating along a monotone stroke approaches z_u from below.
  double z = 0, s = 0;
  const double ds = 1e-4;
  while (s < 20) {
    z += BoucWenRate(p, z, 1.0) * ds;
    s += ds;
  }
  EXPECT_NEAR(z, zu, 1e-6);
}

}  // namespace
}  // namespace halfcar
