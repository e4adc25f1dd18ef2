#include "fitting/fit_parameters.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fitting/synthetic_loops.h"

namespace halfcar::fitting {
namespace {

TEST(FitParameters, NamesRoundTrip) {
  for (int p = 0; p < kNumShared; ++p) EXPECT_EQ(ParamIndex(ParamName(p)), p);
  EXPECT_EQ(ParamIndex("initial_z"), -1);
  EXPECT_EQ(ParamName(kStiffness), "stiffness");
  EXPECT_EQ(ParamName(kGamma), "gamma");
}

// The gauge family: the rescaled parameters give the same force along the same
// displacement, checked with the simulator (not with the formula being tested).
TEST(FitParameters, RescaledHysteresisGivesTheSameForce) {
  for (double n : {1.0, 1.7, 2.0}) {
    SharedVector p{};
    p[kStiffness] = 18000; p[kAlpha] = 0.55; p[kDamping] = 400; p[kA] = 1.5;
    p[kBeta] = 80 * std::pow(0.005, 1 - n); p[kGamma] = 160 * std::pow(0.005, 1 - n);
    p[kN] = n; p[kForceOffset] = 3;
    const SharedVector q = RescaleHysteresis(p, 1.0);
    EXPECT_DOUBLE_EQ(q[kA], 1.0);
    EXPECT_NEAR(q[kAlpha] * q[kStiffness], p[kAlpha] * p[kStiffness], 1e-9);
    SyntheticLoopSpec spec;
    spec.amplitude = 0.012; spec.samples = 500;
    const LoopData a = SimulateLoop(p, spec), b = SimulateLoop(q, spec);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a.force[i], b.force[i], 1e-8 * 300) << i;
    const SharedVector back = RescaleHysteresis(q, 1.5);
    for (int j = 0; j < kNumShared; ++j) EXPECT_NEAR(back[j], p[j], 1e-10 * std::abs(p[j]) + 1e-12);
  }
}

}  // namespace
}  // namespace halfcar::fitting
