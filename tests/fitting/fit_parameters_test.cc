#include "fitting/fit_parameters.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fitting/synthetic_loops.h"

namespace halfcar {
namespace {

TEST(FitParameters, NamesRoundTrip) {
  for (int p = 0; p < fit_parameter::kNumShared; ++p) EXPECT_EQ(ParamIndex(ParamName(p)), p);
  EXPECT_EQ(ParamIndex("initial_z"), -1);
  EXPECT_EQ(ParamName(fit_parameter::kStiffness), "stiffness");
  EXPECT_EQ(ParamName(fit_parameter::kGamma), "gamma");
}

// The gauge family: the rescaled parameters give the same force along the same
// displacement, checked with the simulator (not with the formula being tested).
TEST(FitParameters, RescaledHysteresisGivesTheSameForce) {
  for (double n : {1.0, 1.7, 2.0}) {
    SharedVector p{};
    p[fit_parameter::kStiffness] = 18000; p[fit_parameter::kAlpha] = 0.55; p[fit_parameter::kDamping] = 400; p[fit_parameter::kA] = 1.5;
    p[fit_parameter::kBeta] = 80 * std::pow(0.005, 1 - n); p[fit_parameter::kGamma] = 160 * std::pow(0.005, 1 - n);
    p[fit_parameter::kN] = n; p[fit_parameter::kForceOffset] = 3;
    const SharedVector q = RescaleHysteresis(p, 1.0);
    EXPECT_DOUBLE_EQ(q[fit_parameter::kA], 1.0);
    EXPECT_NEAR(q[fit_parameter::kAlpha] * q[fit_parameter::kStiffness], p[fit_parameter::kAlpha] * p[fit_parameter::kStiffness], 1e-9);
    SyntheticLoopSpec spec;
    spec.amplitude = 0.012; spec.samples = 500;
    const LoopData a = SimulateLoop(p, spec), b = SimulateLoop(q, spec);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a.force[i], b.force[i], 1e-8 * 300) << i;
    const SharedVector back = RescaleHysteresis(q, 1.5);
    for (int j = 0; j < fit_parameter::kNumShared; ++j) EXPECT_NEAR(back[j], p[j], 1e-10 * std::abs(p[j]) + 1e-12);
  }
}

}  // namespace
}  // namespace halfcar
