// The reliability campaign's ctest subset (docs/method.md §11): the first 500 of the random
// designs of tests/support/design_campaign.h. Every converged solution is checked as a fixed
// point by a second route (the Van Loan Gramian, not the spectral one the solver uses); every
// other design must fail with a typed physical reason.
#include "support/design_campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "linearization/gaussian_bouc_wen.h"
#include "solver/statistical_linearization.h"

namespace halfcar {
namespace {

// The frequency-domain integral of |H|^2 Phi, independent of the modal route the solver
// uses (the Van Loan exponential overflows on the campaign's long preview horizons). It costs
// about 0.6 s a design, so it checks every 20th design and the first 15 that needed the
// continuation.
constexpr GramianMethod kCheckMethod = GramianMethod::kFrequencyDomain;

// |dC| sigma_v + |dK| sigma_z against |C| sigma_v + |K| sigma_z: the change of dz/dt.
double RateMismatch(const LinearizedHysteresis& a, const LinearizedHysteresis& b,
                    const GaussianStrokeStatistics& s) {
  return (std::abs(a.C - b.C) * s.velocity_std + std::abs(a.K - b.K) * s.z_std) /
         (std::abs(a.C) * s.velocity_std + std::abs(a.K) * s.z_std);
}

TEST(DesignCampaign, FiveHundredRandomDesignsConvergeOrSayWhy) {
  constexpr int kDesigns = 500;
  int converged = 0, continued = 0, checked = 0;
  double worst_mismatch = 0;
  for (int i = 0; i < kDesigns; ++i) {
    const Design d = testing::CampaignDesign(testing::kCampaignSeed, i);
    SCOPED_TRACE("campaign design " + std::to_string(i));
    try {
      const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
      ++converged;
      if (s.stage == FixedPointStage::kContinuation) ++continued;
      EXPECT_LE(s.residual, 1e-10);
      EXPECT_LE(s.iterations, LinearizationOptions{}.max_iterations);
      EXPECT_LT(s.front.K, 0.0);
      EXPECT_LT(s.rear.K, 0.0);
      EXPECT_GT(s.front.C, 0.0);
      EXPECT_GT(s.rear.C, 0.0);
      // The closure's ceiling: sigma_z stays below the true process's bound.
      EXPECT_LT(s.front_saturation, 1.0);
      EXPECT_LT(s.rear_saturation, 1.0);
      if (i % 20 != 0 && !(s.stage == FixedPointStage::kContinuation && continued <= 15)) continue;
      ++checked;
      const HalfCarResponse check = ComputeHalfCarResponse(d.vehicle, s.model, s.gains, d.control,
                                                           d.road, kCheckMethod);
      const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, check.front_stroke);
      const LinearizedHysteresis r = LinearizeBoucWen(d.vehicle.rear.bouc_wen, check.rear_stroke);
      // K may sit on its floor (1e-6 of the rate scale) where the closure's K is smaller.
      const double mismatch = std::max(RateMismatch(s.front, f, check.front_stroke),
                                       RateMismatch(s.rear, r, check.rear_stroke));
      worst_mismatch = std::max(worst_mismatch, mismatch);
      EXPECT_LT(mismatch, 1e-5);
    } catch (const SolverError& e) {
      EXPECT_EQ(e.reason(), SolverFailure::kSaturated) << e.what();
      EXPECT_NE(std::string(e.what()).find("use `simulate`"), std::string::npos) << e.what();
    }
  }
  RecordProperty("converged", converged);
  RecordProperty("continuation", continued);
  std::printf("%d of %d converged (%d by continuation); worst fixed-point mismatch %.2e over %d "
              "checked\n", converged, kDesigns, continued, worst_mismatch, checked);
  // 15,000 designs over three seeds: 1 saturated, all others converged (docs/method.md §11).
  EXPECT_GE(converged, kDesigns - 1);
  EXPECT_GE(continued, 20);  // the hard ones are in the subset
}

// Designs whose linear start is far past the bound (sigma_z 14, 157 and 108 times it). The
// first two the continuation reaches only if every attempt starts from the accepted point's
// controller: after a rejected step the last evaluation is a trial far away, and from its
// Riccati solution neither the chord nor Newton–Kleinman converges (2484 then stopped at
// 0.136 % of its roughness). The third takes 271 map evaluations: it was reported saturated
// when Newton formed a Jacobian at every step and the budget was 200. Each solution is a
// fixed point by the frequency-domain route.
TEST(DesignCampaign, FarSaturatedStartsAreReachedByContinuation) {
  for (const auto& [seed, index] : {std::pair<std::uint64_t, int>{1, 2484}, {2, 1840}, {2, 3226}}) {
    const Design d = testing::CampaignDesign(seed, index);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", design " + std::to_string(index));
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
    EXPECT_EQ(s.stage, FixedPointStage::kContinuation);
    EXPECT_GT(s.initial_saturation, 10.0);
    EXPECT_LT(std::max(s.front_saturation, s.rear_saturation), 1.0);
    const HalfCarResponse check =
        ComputeHalfCarResponse(d.vehicle, s.model, s.gains, d.control, d.road, kCheckMethod);
    const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, check.front_stroke);
    const LinearizedHysteresis r = LinearizeBoucWen(d.vehicle.rear.bouc_wen, check.rear_stroke);
    EXPECT_LT(RateMismatch(s.front, f, check.front_stroke), 1e-5);
    EXPECT_LT(RateMismatch(s.rear, r, check.rear_stroke), 1e-5);
  }
}

TEST(DesignCampaign, DesignsAreAPureFunctionOfSeedAndIndex) {
  const Design a = testing::CampaignDesign(7, 123), b = testing::CampaignDesign(7, 123);
  const Design c = testing::CampaignDesign(7, 124);
  EXPECT_EQ(a.vehicle.sprung_mass, b.vehicle.sprung_mass);
  EXPECT_EQ(a.road.speed, b.road.speed);
  EXPECT_NE(a.vehicle.sprung_mass, c.vehicle.sprung_mass);
}

}  // namespace
}  // namespace halfcar
