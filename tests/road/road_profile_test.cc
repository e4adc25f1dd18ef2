// The random road: amplitudes, delay, derivative, reproducibility and its PSD.
#include "road/road_profile.h"

#include <cmath>

#include <gtest/gtest.h>

#include "road/psd_estimate.h"

namespace halfcar {
namespace {

const RoadParameters kRoad = [] {
  RoadParameters r;
  r.roughness = 1e-5;
  r.speed = 20;
  return r;
}();

TEST(RoadProfile, LinesCarryTheTargetOneSidedPsd) {
  std::mt19937_64 rng(1);
  const RoadSpectrumOptions opt;  // N = 1000, 100 Hz, jitter 0.05
  const RoadProfile road(kRoad, opt, rng);
  const double dw = road.spacing();
  EXPECT_NEAR(dw, 2 * M_PI * 100 / 1000, 1e-15);
  for (int k : {0, 10, 999}) {
    const double wk = (k + 0.5) * dw;
    // Each line's mean square a^2/2 = S_h(w_k) dw with S_h = 2 c V / w^2.
    EXPECT_NEAR(0.5 * road.amplitude()(k) * road.amplitude()(k), 4e-4 / (wk * wk) * dw,
                1e-12 * 4e-4 / (wk * wk) * dw);
    EXPECT_LE(std::abs(road.frequency()(k) - wk), 0.5 * 0.05 * dw);
    EXPECT_GE(road.phase()(k), 0.0);
    EXPECT_LT(road.phase()(k), 2 * M_PI);
  }
}

TEST(RoadProfile, VelocityIsTheDerivativeAndRearIsTheDelayedFront) {
  std::mt19937_64 rng(2);
  const RoadProfile road(kRoad, {200, 50, 0.05}, rng);
  const double delay = 2.814 / 20;
  for (double t : {0.0, 1.3, 17.77}) {
    const double e = 1e-6;
    const double fd = (road.Displacement(t + e) - road.Displacement(t - e)) / (2 * e);
    EXPECT_NEAR(road.Velocity(t), fd, 1e-7 * std::abs(fd) + 1e-12);
    EXPECT_DOUBLE_EQ(road.Displacement(t, delay), road.Displacement(t - delay));
  }
  // The sampled rear series (phases shifted by w' delay) is the front one shifted in time.
  Eigen::MatrixXcd coef(200, 2);
  coef.col(0) = road.VelocityCoefficients(0.0);
  coef.col(1) = road.VelocityCoefficients(delay);
  const double h = 1e-3;
  const Eigen::MatrixXd s = SampleSpectralSeries(road.Series(coef), 0.0, h, 3000);
  for (int j : {0, 141, 2999}) {
    EXPECT_NEAR(s(j, 0), road.Velocity(j * h), 1e-10);
    EXPECT_NEAR(s(j, 1), road.Velocity(j * h - delay), 1e-10);
  }
  // With a delay of a whole number of samples the two columns are shifted copies.
  Eigen::MatrixXcd c2(200, 2);
  c2.col(0) = road.DisplacementCoefficients(0.0);
  c2.col(1) = road.DisplacementCoefficients(140 * h);
  const Eigen::MatrixXd d = SampleSpectralSeries(road.Series(c2), 0.0, h, 1000);
  EXPECT_LT((d.col(1).tail(860) - d.col(0).head(860)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RoadProfile, SameSeedAndIndexGiveTheSameRoad) {
  std::mt19937_64 a = RealizationGenerator(42, 3), b = RealizationGenerator(42, 3),
                  c = RealizationGenerator(42, 4), d = RealizationGenerator(43, 3);
  const RoadSpectrumOptions opt;
  const RoadProfile ra(kRoad, opt, a), rb(kRoad, opt, b), rc(kRoad, opt, c), rd(kRoad, opt, d);
  EXPECT_EQ(ra.phase(), rb.phase());
  EXPECT_EQ(ra.frequency(), rb.frequency());
  EXPECT_NE(ra.phase(), rc.phase());
  EXPECT_NE(ra.phase(), rd.phase());
}

// Welch estimate of the generated road against the target c V / w^2 (two-sided), i.e.
// 2 c V / w^2 one-sided for the displacement and 2 c V for the velocity, pooled over 4 roads.
TEST(RoadProfile, WelchPsdMatchesTheTarget) {
  const double h = 1e-3;
  const int count = 1 << 17, segment = 1 << 13;  // 131 s records, 8.2 s segments
  const RoadSpectrumOptions opt;
  Eigen::VectorXd disp_psd, vel_psd, w;
  for (int r = 0; r < 4; ++r) {
    std::mt19937_64 rng = RealizationGenerator(5, r);
    const RoadProfile road(kRoad, opt, rng);
    Eigen::MatrixXcd coef(opt.frequencies, 2);
    coef.col(0) = road.DisplacementCoefficients();
    coef.col(1) = road.VelocityCoefficients();
    const Eigen::MatrixXd s = SampleSpectralSeries(road.Series(coef), 0.0, h, count);
    const PsdEstimate pd = WelchPsd(s.col(0), h, segment), pv = WelchPsd(s.col(1), h, segment);
    if (r == 0) {
      disp_psd = pd.psd / 4;
      vel_psd = pv.psd / 4;
      w = pd.frequency;
    } else {
      disp_psd += pd.psd / 4;
      vel_psd += pv.psd / 4;
    }
  }
  const double cv = kRoad.roughness * kRoad.speed;
  const double dw = w(1);
  // Bands of 1 Hz - 90 Hz, 16 bins (~2 Hz) each: 4 x 31 segments x 16 bins (Hann-correlated,
  // ~5 independent) -> relative std ~ 1/sqrt(4 * 31 * 5 / 2) ~ 4 %; bound at 15 %.
  double worst_disp = 0, worst_vel = 0;
  for (Eigen::Index b0 = static_cast<Eigen::Index>(2 * M_PI * 1 / dw);
       w(b0 + 16) < 2 * M_PI * 90; b0 += 16) {
    double d = 0, dt = 0, v = 0;
    for (Eigen::Index b = b0; b < b0 + 16; ++b) {
      d += disp_psd(b);
      dt += 2 * cv / (w(b) * w(b));
      v += vel_psd(b);
    }
    worst_disp = std::max(worst_disp, std::abs(d / dt - 1));
    worst_vel = std::max(worst_vel, std::abs(v / (16 * 2 * cv) - 1));
  }
  EXPECT_LT(worst_disp, 0.15);
  EXPECT_LT(worst_vel, 0.15);
  // No velocity above the cut-off: beyond 110 Hz only Hann leakage remains.
  const Eigen::Index above = static_cast<Eigen::Index>(2 * M_PI * 110 / dw);
  EXPECT_LT(vel_psd.tail(vel_psd.size() - above).maxCoeff(), 1e-4 * 2 * cv);
  // Total velocity variance: sum of a_k^2 w_k'^2 / 2 ~ 2 c V w_c (white over the band).
  const double variance = vel_psd.sum() * dw;
  EXPECT_NEAR(variance / (2 * cv * 2 * M_PI * 100), 1.0, 0.03);
}

}  // namespace
}  // namespace halfcar
