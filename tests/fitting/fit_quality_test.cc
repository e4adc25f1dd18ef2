#include "fitting/fit_quality.h"

#include <cmath>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(FitQuality, HandComputedExample) {
  // measured 0, 2, 4, 6 (mean 3, range 6, SS_tot 20); model 1, 2, 3, 6 (SS_res 2)
  const FitQuality q = ComputeFitQuality({0, 2, 4, 6}, {1, 2, 3, 6});
  EXPECT_DOUBLE_EQ(q.rmse, std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(q.nrmse, std::sqrt(0.5) / 6.0);
  EXPECT_DOUBLE_EQ(q.r2, 0.9);
  EXPECT_EQ(q.samples, 4u);
}

TEST(FitQuality, PerfectFit) {
  const FitQuality q = ComputeFitQuality({1, -3, 2}, {1, -3, 2});
  EXPECT_EQ(q.rmse, 0.0);
  EXPECT_EQ(q.r2, 1.0);
}

}  // namespace
}  // namespace halfcar
