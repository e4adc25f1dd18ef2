// Welch's estimate on signals with known spectra.
#include "road/psd_estimate.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(WelchPsd, WhiteNoiseLevelAndParseval) {
  // Discrete white noise of variance s^2 at spacing h: one-sided PSD s^2 h / pi per rad/s.
  const double h = 1e-2, sigma = 0.3;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, sigma);
  Eigen::VectorXd x(1 << 17);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = g(rng);
  const PsdEstimate p = WelchPsd(x, h, 512);
  EXPECT_EQ(p.segments, 511);
  EXPECT_NEAR(p.frequency(p.frequency.size() - 1), M_PI / h, 1e-12);
  const double level = sigma * sigma * h / M_PI;
  // Mean over the interior 250 bins of 511 averaged periodograms: relative std ~ 0.3 %.
  const double mean = p.psd.segment(3, 250).mean();
  EXPECT_NEAR(mean / level, 1.0, 0.02);
  const double dw = p.frequency(1);
  EXPECT_NEAR(p.psd.sum() * dw / (sigma * sigma), 1.0, 0.02);
}

TEST(WelchPsd, SinusoidPowerIsItsMeanSquare) {
  const double h = 1e-3, a = 2.0, w0 = 2 * M_PI * 37.3;
  Eigen::VectorXd x(40000);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = a * std::cos(w0 * i * h + 0.4);
  const PsdEstimate p = WelchPsd(x, h, 4096);
  const double dw = p.frequency(1);
  // Integral over the Hann main lobe (+-2 bins) and neighbours holds a^2 / 2.
  const Eigen::Index peak = static_cast<Eigen::Index>(std::round(w0 / dw));
  EXPECT_NEAR(p.psd.segment(peak - 4, 9).sum() * dw, a * a / 2, 1e-3 * a * a);
  Eigen::Index arg;
  p.psd.maxCoeff(&arg);
  EXPECT_LE(std::abs(arg - peak), 1);
}

TEST(WelchPsd, RejectsBadSegmentLength) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(100);
  EXPECT_THROW(WelchPsd(x, 1e-3, 4), std::invalid_argument);
  EXPECT_THROW(WelchPsd(x, 1e-3, 101), std::invalid_argument);
  EXPECT_THROW(WelchPsd(x, 0.0, 64), std::invalid_argument);
}

}  // namespace
}  // namespace halfcar
