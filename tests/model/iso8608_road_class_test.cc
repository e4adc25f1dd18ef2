#include "model/iso8608_road_class.h"

#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(Iso8608RoadClass, GeometricMeansOfTheStandard) {
  const char* classes[] = {"A", "B", "C", "D", "E", "F", "G", "H"};
  const double gd[] = {16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6};
  for (int k = 0; k < 8; ++k) {
    EXPECT_DOUBLE_EQ(*Iso8608DisplacementPsd(classes[k]), gd[k]) << classes[k];
    EXPECT_DOUBLE_EQ(*Iso8608Roughness(classes[k]), M_PI * 0.01 * gd[k]) << classes[k];
    EXPECT_EQ(Iso8608ClassOf(*Iso8608Roughness(classes[k])), classes[k]);
  }
  for (const char* bad : {"", "I", "c", "AB", "0"}) {
    EXPECT_FALSE(Iso8608Roughness(bad).has_value()) << bad;
  }
}

TEST(Iso8608RoadClass, SeedRoughnessLiesInClassC) {
  // c = 1e-5 m is Gd(n0) = 3.18e-4 m^3, inside C's band [128e-6, 512e-6).
  EXPECT_EQ(Iso8608ClassOf(1e-5), "C");
  // Band edges: a factor of 2 either side of the geometric mean.
  const double c_of = M_PI * 0.01;
  EXPECT_EQ(Iso8608ClassOf(c_of * 127e-6), "B");
  EXPECT_EQ(Iso8608ClassOf(c_of * 129e-6), "C");
  EXPECT_EQ(Iso8608ClassOf(c_of * 511e-6), "C");
  EXPECT_EQ(Iso8608ClassOf(c_of * 513e-6), "D");
  EXPECT_EQ(Iso8608ClassOf(1e-12), "A");
  EXPECT_EQ(Iso8608ClassOf(1.0), "H");
}

TEST(Iso8608RoadClass, ConversionKeepsTheVarianceOfEveryBand) {
  // Independent route: the road displacement variance in a spatial band [n1, n2], from the
  // standard's one-sided Gd(n) integrated over n, equals that of the spec's two-sided
  // Phi(omega) = c V / omega^2 over +-[2 pi n1 V, 2 pi n2 V], at any speed.
  using Quad = boost::math::quadrature::gauss_kronrod<double, 31>;
  for (const char* k : {"A", "C", "H"}) {
    const double gd0 = *Iso8608DisplacementPsd(k), c = *Iso8608Roughness(k);
    for (double V : {5.0, 25.0}) {
      const double n1 = 0.05, n2 = 2.0;
      const double spatial = Quad::integrate(
          [&](double n) { return gd0 * std::pow(n / 0.1, -2.0); }, n1, n2);
      const double temporal = 2.0 * Quad::integrate(
          [&](double w) { return c * V / (w * w); }, 2 * M_PI * n1 * V, 2 * M_PI * n2 * V);
      EXPECT_NEAR(temporal, spatial, 1e-10 * spatial) << k << " V " << V;
    }
  }
}

}  // namespace
}  // namespace halfcar
