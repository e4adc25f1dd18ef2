// Pooling of per-realization mean squares.
#include "simulation/rms_statistics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

// The quantiles as scipy.stats prints them (tests/reference/reference_values.py).
TEST(RmsStatistics, StudentQuantileMatchesTables) {
  EXPECT_NEAR(StudentTQuantile(0.95, 9), 2.262157, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.99, 20), 2.845340, 1e-6);
  // Large dof: z + (z^3 + z) / (4 nu) (Cornish-Fisher), z = 1.959963985.
  const double z = 1.959963985;
  EXPECT_NEAR(StudentTQuantile(0.95, 100000), z + (z * z * z + z) / 4e5, 1e-8);
}

TEST(RmsStatistics, HandComputedCase) {
  Eigen::MatrixXd m(4, 1);
  m << 1.0, 2.0, 3.0, 6.0;  // mean 3, sample variance 14/3
  const RmsStatistics s = PoolRms(m, 0.95);
  const double se_m = std::sqrt(14.0 / 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.rms(0), std::sqrt(3.0));
  EXPECT_NEAR(s.standard_error(0), se_m / (2 * std::sqrt(3.0)), 1e-15);
  const double t = StudentTQuantile(0.95, 3);
  EXPECT_NEAR(s.lower(0), std::sqrt(std::max(0.0, 3 - t * se_m)), 1e-15);
  EXPECT_NEAR(s.upper(0), std::sqrt(3 + t * se_m), 1e-15);
  EXPECT_THROW(PoolRms(m.topRows(1)), std::invalid_argument);
}

// Coverage: the 95 % interval holds the true rms in about 95 % of repeated studies.
TEST(RmsStatistics, IntervalCoverage) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const int studies = 2000, R = 20;
  int covered = 0;
  for (int s = 0; s < studies; ++s) {
    Eigen::MatrixXd m(R, 1);
    // Mean squares of 50 unit Gaussian samples: mean 1.
    for (int r = 0; r < R; ++r) {
      double acc = 0;
      for (int i = 0; i < 50; ++i) acc += std::pow(g(rng), 2);
      m(r, 0) = acc / 50;
    }
    const RmsStatistics st = PoolRms(m);
    covered += st.lower(0) <= 1.0 && 1.0 <= st.upper(0);
  }
  // Binomial std of the coverage over 2000 studies ~ 0.5 %.
  EXPECT_NEAR(covered / double(studies), 0.95, 0.02);
}

}  // namespace
}  // namespace halfcar
