// The fast samplers of a cosine sum against direct evaluation.
#include "road/spectral_series.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "numerics/lanes.h"

namespace halfcar {
namespace {

// N lines at (k - 1/2) dw + jitter with random complex coefficients.
SpectralSeries RandomSeries(int n, double dw, double jitter, int channels, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SpectralSeries s;
  s.spacing = dw;
  s.offset.resize(n);
  s.coefficient.resize(n, channels);
  for (int k = 0; k < n; ++k) {
    s.offset(k) = 0.5 * jitter * dw * u(rng);
    for (int c = 0; c < channels; ++c) s.coefficient(k, c) = {u(rng), u(rng)};
  }
  return s;
}

double Scale(const SpectralSeries& s) { return s.coefficient.cwiseAbs().colwise().sum().maxCoeff(); }

TEST(SpectralSeries, FftMatchesDirectWithJitterOffsetAndOddChannelCount) {
  // dw = 2 pi 100 / 200, h = 1e-3: M = 4 pi / (dw h) = 4000 = 2^5 5^3.
  const SpectralSeries s = RandomSeries(200, 2 * M_PI * 100 / 200, 0.05, 3, 1);
  const double h = 1e-3;
  ASSERT_TRUE(FftSamplingApplies(s, h));
  const Eigen::MatrixXd fast = SampleSpectralSeries(s, -0.37, h, 9000, SeriesSampling::kFft);
  const Eigen::MatrixXd ref = SampleSpectralSeries(s, -0.37, h, 9000, SeriesSampling::kDirect);
  // 9000 samples > M: the periodic wrap is exercised. Taylor remainder 1e-12 per unit scale.
  EXPECT_LT((fast - ref).cwiseAbs().maxCoeff(), 1e-10 * Scale(s));
}

TEST(SpectralSeries, FftSplitsIntoBlocksWhenTheJitterIsLarge) {
  // jitter 0.9 dw: |delta| h count / 2 >> 1, several Taylor blocks.
  const SpectralSeries s = RandomSeries(100, 2 * M_PI * 50 / 100, 0.9, 2, 2);
  const double h = 2e-3;  // M = 4 pi / (pi h) = 2000
  ASSERT_TRUE(FftSamplingApplies(s, h));
  const Eigen::MatrixXd fast = SampleSpectralSeries(s, 3.0, h, 20000, SeriesSampling::kFft);
  const Eigen::MatrixXd ref = SampleSpectralSeries(s, 3.0, h, 20000, SeriesSampling::kDirect);
  EXPECT_LT((fast - ref).cwiseAbs().maxCoeff(), 1e-10 * Scale(s));
}

// The FFT route sums its orders four samples at a time in SIMD lanes, the rest one by one:
// the baseline and AVX2 variants give the same bits, and both agree with direct evaluation.
TEST(SpectralSeries, FftGivesTheSameBitsOnEveryInstructionSet) {
  // M = 4000 (even: M/2-point transforms and the twiddle) and M = 1125 = 3^2 5^3 (odd: M-point).
  const double h = 1e-3;
  for (const SpectralSeries& s : {RandomSeries(200, 2 * M_PI * 100 / 200, 0.05, 3, 3),
                                  RandomSeries(50, 4 * M_PI / (1125 * h), 0.05, 3, 4)}) {
    ASSERT_TRUE(FftSamplingApplies(s, h));
    const Eigen::MatrixXd fast = SampleSpectralSeries(s, 0.25, h, 9003, SeriesSampling::kFft);
    Eigen::MatrixXd baseline = fast;
    if (UseAvx2Variants()) {  // else the baseline variant is the only one
      ScopedBaselineVariants baseline_only;
      baseline = SampleSpectralSeries(s, 0.25, h, 9003, SeriesSampling::kFft);
    }
    EXPECT_TRUE(fast == baseline);
    const Eigen::MatrixXd ref = SampleSpectralSeries(s, 0.25, h, 9003, SeriesSampling::kDirect);
    EXPECT_LT((fast - ref).cwiseAbs().maxCoeff(), 1e-10 * Scale(s)) << s.size();
    EXPECT_LT((baseline - ref).cwiseAbs().maxCoeff(), 1e-10 * Scale(s)) << s.size();
  }
}

TEST(SpectralSeries, PhasorMatchesDirectOnAnyGrid) {
  const SpectralSeries s = RandomSeries(300, 0.6, 0.05, 2, 3);
  const double h = 1.234e-3;
  EXPECT_FALSE(FftSamplingApplies(s, h));
  EXPECT_EQ(ChooseSampling(s, h), SeriesSampling::kPhasor);
  EXPECT_THROW(SampleSpectralSeries(s, 0, h, 10, SeriesSampling::kFft), std::invalid_argument);
  const Eigen::MatrixXd fast = SampleSpectralSeries(s, 10.0, h, 5000, SeriesSampling::kAuto);
  const Eigen::MatrixXd ref = SampleSpectralSeries(s, 10.0, h, 5000, SeriesSampling::kDirect);
  EXPECT_LT((fast - ref).cwiseAbs().maxCoeff(), 1e-11 * Scale(s));
}

TEST(SpectralSeries, FftRefusesGridsItCannotRepresent) {
  const SpectralSeries s = RandomSeries(1000, 2 * M_PI * 100 / 1000, 0.05, 1, 4);
  EXPECT_TRUE(FftSamplingApplies(s, 5e-4));   // M = 40000
  EXPECT_FALSE(FftSamplingApplies(s, 3e-3));  // M = 6666.7, not an integer
  EXPECT_TRUE(FftSamplingApplies(s, 5e-3));   // M = 4000 = 4 N: packed halves just fit
  EXPECT_FALSE(FftSamplingApplies(s, 1e-2));  // M = 2000 < 4 N: packed spectra would overlap
  EXPECT_FALSE(FftSamplingApplies(s, 20.0 / 4001));  // M = 4001, a prime: slow FFT
}

}  // namespace
}  // namespace halfcar
