#include "fitting/bouc_wen_fit.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fitting/synthetic_loops.h"

namespace halfcar {
namespace {

struct Case {
  const char* name;
  double n, damping, offset;
};

// A spring saturating near 6 mm, probed at 4, 8 and 16 mm.
SharedVector Truth(const Case& c, double A = 1.0) {
  SharedVector p{};
  p[fit_parameter::kStiffness] = 20000; p[fit_parameter::kAlpha] = 0.45; p[fit_parameter::kDamping] = c.damping; p[fit_parameter::kA] = A;
  const double saturation = A / std::pow(0.006, c.n);  // beta + gamma
  p[fit_parameter::kBeta] = 0.25 * saturation; p[fit_parameter::kGamma] = 0.75 * saturation;
  p[fit_parameter::kN] = c.n; p[fit_parameter::kForceOffset] = c.offset;
  return p;
}

std::vector<LoopData> Loops(const SharedVector& p, double noise, uint64_t seed, int samples = 600) {
  std::vector<LoopData> loops;
  const double amplitudes[3] = {0.004, 0.008, 0.016}, frequencies[3] = {0.5, 1.0, 2.0};
  for (int l = 0; l < 3; ++l) {
    SyntheticLoopSpec spec;
    spec.amplitude = amplitudes[l]; spec.frequency = frequencies[l]; spec.cycles = 2.5;
    spec.samples = samples; spec.force_noise = noise; spec.seed = seed + l;
    loops.push_back(SimulateLoop(p, spec));
  }
  return loops;
}

const Case kCases[] = {{"n1_no_damping", 1.0, 0.0, 0.0},
                       {"n2_damping", 2.0, 600.0, 0.0},
                       {"n1.5_damping_offset", 1.5, 300.0, 25.0}};

TEST(BoucWenFit, NoiseFreeLoopsRecoverParametersAccurately) {
  for (const Case& c : kCases) {
    const SharedVector truth = Truth(c);
    FitOptions o;
    if (c.damping == 0.0) o.fixed[fit_parameter::kDamping] = 0.0;  // c >= 0 bound would sit on the optimum
    const FitResult r = FitBoucWen(Loops(truth, 0.0, 1, 1500), o);
    EXPECT_TRUE(r.converged) << c.name << " " << r.termination;
    // The fit's piecewise-linear displacement misses the sinusoid's peaks between samples:
    // a force discrepancy near 1e-5 of the range, which the weakly identified shape
    // parameters (beta, gamma, n: correlations ~0.99) amplify to a few 1e-4.
    for (int p = 0; p < fit_parameter::kNumShared; ++p) {
      const bool shape = p == fit_parameter::kBeta || p == fit_parameter::kGamma || p == fit_parameter::kN;
      EXPECT_NEAR(r.parameters[p], truth[p], (shape ? 1e-3 : 2e-4) * std::abs(truth[p]) + 1e-4)
          << c.name << " " << ParamName(p);
    }
    EXPECT_GT(r.overall.r2, 1 - 1e-8) << c.name;
  }
}

TEST(BoucWenFit, NoisyLoopsRecoverParametersWithinReportedUncertainty) {
  for (const Case& c : kCases) {
    for (uint64_t seed : {11u, 23u}) {
      const SharedVector truth = Truth(c);
      FitOptions o;
      const FitResult r = FitBoucWen(Loops(truth, 0.01, seed), o);
      ASSERT_TRUE(r.covariance_available) << c.name;
      EXPECT_TRUE(r.converged) << c.name;
      for (int p = 0; p < fit_parameter::kNumShared; ++p) {
        if (r.fixed[p]) continue;
        const double se = r.std_errors[p];
        ASSERT_TRUE(std::isfinite(se) && se > 0) << c.name << " " << ParamName(p);
        // 4 sigma: a wrong estimate or a wrong (too small) standard error fails this.
        EXPECT_LE(std::abs(r.parameters[p] - truth[p]), 4 * se + (p == fit_parameter::kDamping && c.damping == 0 ? 4 * se : 0))
            << c.name << " seed " << seed << " " << ParamName(p) << " = " << r.parameters[p]
            << " +- " << se << ", true " << truth[p];
      }
      // The uncertainties are informative, not vacuous: stiffness to better than 2 %.
      EXPECT_LT(r.std_errors[fit_parameter::kStiffness], 0.02 * truth[fit_parameter::kStiffness]) << c.name;
      // Residual scatter recovers the injected noise (1 % of each loop's force range).
      EXPECT_NEAR(r.loop_quality[2].nrmse, 0.01, 0.0015) << c.name;
      EXPECT_TRUE(r.warnings.empty()) << c.name << ": " << r.warnings.front();
    }
  }
}

TEST(BoucWenFit, GaugeHeldByFixedAOrDefaultEquivalent) {
  const SharedVector truth = Truth(kCases[2], 1.5);
  const std::vector<LoopData> loops = Loops(truth, 0.0, 1, 1500);
  FitOptions paper;
  paper.fixed[fit_parameter::kA] = 1.5;
  const FitResult r15 = FitBoucWen(loops, paper);
  EXPECT_FALSE(r15.gauge.by_default);
  for (int p = 0; p < fit_parameter::kNumShared; ++p) EXPECT_NEAR(r15.parameters[p], truth[p], 1e-3 * std::abs(truth[p]) + 1e-4);
  const FitResult r1 = FitBoucWen(loops, FitOptions{});
  EXPECT_TRUE(r1.gauge.by_default);
  EXPECT_EQ(r1.gauge.parameter, fit_parameter::kA);
  const SharedVector equivalent = RescaleHysteresis(truth, 1.0);
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    EXPECT_NEAR(r1.parameters[p], equivalent[p], 1e-3 * std::abs(equivalent[p]) + 1e-4) << ParamName(p);
  }
}

TEST(BoucWenFit, FixingAlphaHoldsItAndFreesA) {
  const SharedVector truth = Truth(kCases[1]);
  FitOptions o;
  o.fixed[fit_parameter::kAlpha] = truth[fit_parameter::kAlpha];
  const FitResult r = FitBoucWen(Loops(truth, 0.0, 1, 1500), o);
  EXPECT_EQ(r.gauge.parameter, fit_parameter::kAlpha);
  EXPECT_EQ(r.parameters[fit_parameter::kAlpha], truth[fit_parameter::kAlpha]);
  EXPECT_FALSE(r.fixed[fit_parameter::kA]);
  EXPECT_NEAR(r.parameters[fit_parameter::kA], 1.0, 1e-3);
  EXPECT_NEAR(r.parameters[fit_parameter::kStiffness], truth[fit_parameter::kStiffness], 1e-3 * truth[fit_parameter::kStiffness]);
}

TEST(BoucWenFit, PoorUserGuessIsRescuedByGridStart) {
  const SharedVector truth = Truth(kCases[0]);
  FitOptions o;
  o.fixed[fit_parameter::kDamping] = 0.0;
  o.initial[fit_parameter::kStiffness] = 500;
  o.initial[fit_parameter::kAlpha] = 0.99;
  o.initial[fit_parameter::kBeta] = 1e5;
  o.initial[fit_parameter::kGamma] = -9e4;
  o.starts = 2;
  const FitResult r = FitBoucWen(Loops(truth, 0.0, 1, 1500), o);
  ASSERT_EQ(r.starts.size(), 2u);
  EXPECT_EQ(r.starts[0].source, "initial");
  EXPECT_NEAR(r.parameters[fit_parameter::kStiffness], truth[fit_parameter::kStiffness], 1e-3 * truth[fit_parameter::kStiffness]);
  EXPECT_NEAR(r.parameters[fit_parameter::kGamma], truth[fit_parameter::kGamma], 1e-3 * truth[fit_parameter::kGamma]);
}

TEST(BoucWenFit, RobustLossResistsOutliers) {
  const SharedVector truth = Truth(kCases[2]);
  std::vector<LoopData> loops = Loops(truth, 0.005, 5);
  // Every 37th sample is a 150 N spike (a slipping clamp, say).
  for (auto& loop : loops)
    for (size_t i = 0; i < loop.size(); i += 37) loop.force[i] += 150;
  FitOptions plain;
  FitOptions huber;
  huber.loss = LossKind::kHuber;
  huber.loss_scale = 5.0;
  const FitResult a = FitBoucWen(loops, plain), b = FitBoucWen(loops, huber);
  auto error = [&](const FitResult& r) {
    return std::abs(r.parameters[fit_parameter::kForceOffset] - truth[fit_parameter::kForceOffset]);
  };
  EXPECT_LT(error(b), 0.25 * error(a));
  EXPECT_NEAR(b.parameters[fit_parameter::kStiffness], truth[fit_parameter::kStiffness], 0.01 * truth[fit_parameter::kStiffness]);
}

TEST(BoucWenFit, SmallAmplitudeLoopsWarnOfUnresolvedCombination) {
  // Far below saturation (0.3 mm against 6 mm) z ~ A x: beta, gamma and the split of k
  // between alpha k x and (1 - alpha) k z are barely visible in the force.
  const SharedVector truth = Truth(kCases[0]);
  std::vector<LoopData> loops;
  SyntheticLoopSpec spec;
  spec.amplitude = 0.0003; spec.samples = 800; spec.force_noise = 0.01; spec.seed = 3;
  loops.push_back(SimulateLoop(truth, spec));
  const FitResult r = FitBoucWen(loops, FitOptions{});
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("ill-conditioned") != std::string::npos;
  EXPECT_TRUE(warned) << "reciprocal condition " << r.reciprocal_condition;
}

TEST(BoucWenFit, ModelForceOfTrueParametersMatchesData) {
  const SharedVector truth = Truth(kCases[1]);
  const auto loops = Loops(truth, 0.0, 1, 1500);
  const auto force = ModelForce(loops[1], truth, 0.0);
  for (size_t i = 0; i < force.size(); ++i) EXPECT_NEAR(force[i], loops[1].force[i], 0.05);
}

}  // namespace
}  // namespace halfcar
