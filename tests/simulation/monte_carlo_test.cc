// Monte Carlo against the band-limited equivalent-linear theory; determinism.
#include "simulation/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "simulation/band_limited_response.h"
#include "simulation/rms_statistics.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

Eigen::VectorXd Diagonal(const HalfCarResponse& r) { return r.covariance.diagonal().cwiseSqrt(); }

// Each listed output's band-limited linear rms lies in the Monte Carlo interval at a
// family-wise level of 99 % (Bonferroni: 1 - 0.01 / m per output).
void ExpectAgreement(const Design& design, const std::vector<int>& outputs, int R, double duration) {
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.realizations = R;
  opt.duration = duration;
  opt.transient = 10;
  opt.seed = 2024;
  opt.threads = 2;
  const MonteCarloResult mc = RunMonteCarlo(design, lin, opt);
  EXPECT_EQ(mc.sampling, SeriesSampling::kFft);
  const HalfCarResponse band = BandLimitedHalfCarResponse(
      design.vehicle, lin.model, lin.gains, design.control, design.road, 2 * M_PI * 100);
  const Eigen::VectorXd reference = Diagonal(band);
  const RmsStatistics s = PoolRms(mc.mean_squares, 1 - 0.01 / outputs.size());
  for (int c : outputs) {
    EXPECT_GE(reference(c), s.lower(c)) << "output " << c << " mc " << s.rms(c) << " se "
                                        << s.standard_error(c) << " linear " << reference(c);
    EXPECT_LE(reference(c), s.upper(c)) << "output " << c << " mc " << s.rms(c) << " se "
                                        << s.standard_error(c) << " linear " << reference(c);
    // The interval is informative: sampling error below 3 % of the value.
    EXPECT_LT(s.standard_error(c), 0.03 * s.rms(c)) << c;
  }
}

std::vector<int> AllOutputs(bool with_hysteretic) {
  std::vector<int> out;
  for (int c = 0; c < output::kCount; ++c) {
    if (!with_hysteretic && (c == output::kFrontHysteretic || c == output::kRearHysteretic)) continue;
    out.push_back(c);
  }
  return out;
}

// Seed vehicle: Bouc–Wen with beta = gamma = 0.5 1/m and mm strokes is nearly linear, so the
// equivalent-linear model is accurate for every output including z.
TEST(MonteCarlo, NearlyLinearSeedVehicleAgreesWithoutPreview) {
  ExpectAgreement(testing::SeedDesign(0.0), AllOutputs(true), 8, 50);
}

TEST(MonteCarlo, NearlyLinearSeedVehicleAgreesWithPreview) {
  ExpectAgreement(testing::SeedDesign(2.0), AllOutputs(true), 8, 50);
}

// Linear springs (alpha = 1): the simulated model is exactly linear in the mechanics, which
// checks the road scaling 2 pi c V and the preview feedforward end to end. z is left out:
// it does not act on the mechanics and follows the nonlinear law.
TEST(MonteCarlo, LinearVehicleAgreesWithTheLinearTheory) {
  ExpectAgreement(testing::SeedDesign(2.0, 1.0), AllOutputs(false), 8, 50);
}

// The controller that weighs the body's accelerations (docs/method.md §3) runs in the time
// loop as its gains say: linear springs, heave and pitch weighted, every mechanical output
// and the control forces at the same 99 % family-wise level.
TEST(MonteCarlo, LinearVehicleWithAccelerationWeightsAgreesWithTheLinearTheory) {
  Design d = testing::SeedDesign(2.0, 1.0);
  d.control.body = {0.1, 0.03};
  ExpectAgreement(d, AllOutputs(false), 8, 50);
}

// Strong hysteresis (beta = gamma = 100 1/m, z saturates near A / 200 = 7.5 mm): the
// Gaussian closure underestimates the rms of z, while stroke and tyre deflection, which z
// influences only through (1 - alpha) k, stay close. A simulation agreeing on z here would not
// be integrating the Bouc–Wen law. The sampling part of each bound is t standard errors, t the
// Student quantile with R - 1 degrees of freedom at level 1 - 1e-3 over the 6 comparisons
// (Bonferroni); the closure's own error on the mechanical outputs is allowed 1 % of the value
// (docs/method.md §7: they agree to about 1 % with strong hysteresis).
TEST(MonteCarlo, StrongHysteresisSeparatesZFromTheEquivalentLinearValue) {
  nlohmann::json spec = testing::SeedSpec();
  for (const char* axle : {"front", "rear"}) {
    spec["vehicle"][axle]["bouc_wen"]["beta"] = 100;
    spec["vehicle"][axle]["bouc_wen"]["gamma"] = 100;
  }
  const Design design = ParseDesignSpec(spec, HALFCAR_SOURCE_DIR).design;
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.realizations = 6;
  opt.duration = 40;
  opt.transient = 5;
  opt.threads = 2;
  const MonteCarloResult mc = RunMonteCarlo(design, lin, opt);
  const Eigen::VectorXd linear = Diagonal(BandLimitedHalfCarResponse(
      design.vehicle, lin.model, lin.gains, design.control, design.road, 2 * M_PI * 100));
  const RmsStatistics& s = mc.statistics;
  const double t = StudentTQuantile(1 - 1e-3 / (2 * 6), opt.realizations - 1);
  // z: above the closure's value by more than sampling explains, by a fraction of the order
  // of the 10 % docs/method.md §7 gives, and below the law's bound (A / (beta + gamma))^(1/n),
  // which no z exceeds.
  const BoucWenParameters& law = design.vehicle.front.bouc_wen;
  const double z_ultimate = std::pow(law.A / (law.beta + law.gamma), 1 / law.n);
  for (int z : {output::kFrontHysteretic, output::kRearHysteretic}) {
    EXPECT_GT(s.rms(z) - linear(z), t * s.standard_error(z)) << z;
    EXPECT_GT(s.rms(z), 1.05 * linear(z)) << z;
    EXPECT_LT(s.rms(z), z_ultimate) << z;
  }
  for (int c : {output::kFrontStroke, output::kRearStroke, output::kFrontTyreDeflection,
                output::kRearTyreDeflection}) {
    EXPECT_NEAR(s.rms(c), linear(c), t * s.standard_error(c) + 0.01 * linear(c))
        << c << ": simulated " << s.rms(c) << " se " << s.standard_error(c) << " linear " << linear(c);
  }
}

// Realizations run up to kLanes at a time (PlanRealizationBatches): 9 of them in batches of
// 3 + 3 + 3 on 1, 3 or 4 threads and 2 + 2 + 2 + 3 on 2. Any thread count, the task route (in
// batches that start at 1 when realization 0 runs apart for its histories) and each
// realization alone give the same bits.
TEST(MonteCarlo, SameSeedGivesIdenticalNumbersForAnyThreadCount) {
  Design design = testing::SeedDesign(2.0);
  design.vehicle.front.rattle_space = 0.003;
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.realizations = 9;
  opt.duration = 4;
  opt.transient = 1;
  opt.threads = 1;
  const MonteCarloResult one = RunMonteCarlo(design, lin, opt);
  for (int threads : {2, 3, 4}) {
    opt.threads = threads;
    const MonteCarloResult more = RunMonteCarlo(design, lin, opt);
    EXPECT_EQ(more.threads, threads);
    EXPECT_TRUE(one.mean_squares == more.mean_squares) << threads;
    EXPECT_TRUE(one.ride_samples == more.ride_samples) << threads;
  }
  for (int i = 0; i < opt.realizations; ++i) {
    const RealizationResult alone = RunRealization(design, lin, opt, i);
    EXPECT_TRUE(one.mean_squares.row(i) == alone.mean_square.transpose()) << i;
    EXPECT_TRUE(one.ride_samples.row(i) == alone.ride.transpose()) << i;
  }
  for (bool with_first : {false, true}) {
    LocalTaskExecutor executor(MakeRealizationTaskFunction(design, lin, opt), 2);
    FirstRealization first;
    const MonteCarloResult tasks =
        RunMonteCarlo(design, lin, opt, executor, nullptr, with_first ? &first : nullptr);
    EXPECT_TRUE(one.mean_squares == tasks.mean_squares) << with_first;
    EXPECT_TRUE(one.ride_samples == tasks.ride_samples) << with_first;
  }
  opt.seed = 2;
  const MonteCarloResult other = RunMonteCarlo(design, lin, opt);
  EXPECT_NE(one.mean_squares, other.mean_squares);
}

// The plan covers 0 .. R - 1 in order, batches of at most max_batch whose sizes differ by at
// most one, and gives no worker more batches than batches of max_batch would.
TEST(MonteCarlo, BatchPlanSharesRealizationsEvenlyWithoutMoreRounds) {
  for (int R = 1; R <= 40; ++R) {
    for (int threads = 1; threads <= 5; ++threads) {
      for (int max_batch = 1; max_batch <= kLanes; ++max_batch) {
        const std::vector<RealizationBatch> plan = PlanRealizationBatches(R, threads, max_batch);
        const int full = (R + max_batch - 1) / max_batch;
        const int rounds = (full + threads - 1) / threads;
        const std::string where = "R " + std::to_string(R) + ", threads " +
                                  std::to_string(threads) + ", max " + std::to_string(max_batch);
        ASSERT_FALSE(plan.empty()) << where;
        if (rounds == 1) {
          EXPECT_EQ(static_cast<int>(plan.size()), full) << where;  // no extra integrations
        }
        EXPECT_LE(static_cast<int>(plan.size()), rounds * threads) << where;
        EXPECT_LE((static_cast<int>(plan.size()) + threads - 1) / threads, rounds) << where;
        int next = 0, smallest = R, largest = 0;
        for (const RealizationBatch& b : plan) {
          EXPECT_EQ(b.first, next) << where;
          EXPECT_GE(b.count, 1) << where;
          EXPECT_LE(b.count, max_batch) << where;
          smallest = std::min(smallest, b.count);
          largest = std::max(largest, b.count);
          next += b.count;
        }
        EXPECT_EQ(next, R) << where;
        EXPECT_LE(largest - smallest, 1) << where;
      }
    }
  }
  auto counts = [](int R, int threads, int max_batch) {
    std::vector<int> c;
    for (const RealizationBatch& b : PlanRealizationBatches(R, threads, max_batch)) c.push_back(b.count);
    return c;
  };
  EXPECT_EQ(counts(20, 2, 4), (std::vector<int>{3, 3, 3, 3, 4, 4}));  // 10 a worker, not 12 and 8
  EXPECT_EQ(counts(12, 2, 4), (std::vector<int>{3, 3, 3, 3}));
  EXPECT_EQ(counts(16, 2, 4), (std::vector<int>{4, 4, 4, 4}));
  EXPECT_EQ(counts(7, 1, 4), (std::vector<int>{3, 4}));
  EXPECT_EQ(counts(20, 8, 4), (std::vector<int>{4, 4, 4, 4, 4}));  // one round: batches of 4
  EXPECT_EQ(counts(3, 4, 4), (std::vector<int>{3}));
  EXPECT_EQ(counts(9, 1, 4), (std::vector<int>{3, 3, 3}));  // the thread-count test's batches
  EXPECT_EQ(counts(9, 2, 4), (std::vector<int>{2, 2, 2, 3}));
  EXPECT_EQ(PlanRealizationBatches(200, 2, 4).size(), 50u);
  EXPECT_THROW(PlanRealizationBatches(0, 2, 4), std::invalid_argument);
  EXPECT_THROW(PlanRealizationBatches(5, 0, 4), std::invalid_argument);
}

TEST(MonteCarlo, LongRecordsRunInSmallerBatches) {
  MonteCarloOptions opt;  // 100 s at 1 ms: 6.4 MB of inputs a realization
  EXPECT_EQ(RealizationsPerBatch(opt), kLanes);
  opt.duration = 1500;  // 1.5e6 steps: 96 MB each, two fit in 256 MB
  EXPECT_EQ(RealizationsPerBatch(opt), 2);
  opt.duration = 20000;  // 2e7 steps: 1.28 GB, alone
  EXPECT_EQ(RealizationsPerBatch(opt), 1);
}

TEST(MonteCarlo, FftAndPhasorRoadSamplingGiveTheSameRealization) {
  const Design design = testing::SeedDesign(2.0);
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.duration = 3;
  opt.transient = 0.5;
  SeriesSampling used;
  const RealizationResult fft = RunRealization(design, lin, opt, 5, nullptr, SeriesSampling::kFft, &used);
  EXPECT_EQ(used, SeriesSampling::kFft);
  const RealizationResult phasor = RunRealization(design, lin, opt, 5, nullptr, SeriesSampling::kPhasor, &used);
  EXPECT_EQ(used, SeriesSampling::kPhasor);
  for (int c = 0; c < output::kCount; ++c) {
    EXPECT_NEAR(fft.mean_square(c), phasor.mean_square(c), 1e-8 * phasor.mean_square(c)) << c;
  }
}

}  // namespace
}  // namespace halfcar
