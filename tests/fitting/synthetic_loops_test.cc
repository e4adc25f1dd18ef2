#include "fitting/synthetic_loops.h"

#include <cmath>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

// Closed forms of the first loading branch (z >= 0, x' > 0, z(0) = 0): dz/dx = A - s z^n
// with s = beta + gamma:  n = 1: z = A/s (1 - exp(-s x));  n = 2: z = sqrt(A/s) tanh(sqrt(A s) x).
SharedVector Spring(double n, double beta, double gamma) {
  SharedVector p{};
  p[fit_parameter::kStiffness] = 10000; p[fit_parameter::kAlpha] = 0.0; p[fit_parameter::kDamping] = 0; p[fit_parameter::kA] = 1.3;
  p[fit_parameter::kBeta] = beta; p[fit_parameter::kGamma] = gamma; p[fit_parameter::kN] = n; p[fit_parameter::kForceOffset] = 0;
  return p;
}

TEST(SyntheticLoops, FirstLoadingBranchMatchesClosedFormN1) {
  const SharedVector p = Spring(1.0, 60, 140);
  SyntheticLoopSpec spec;
  spec.amplitude = 0.02; spec.frequency = 1.0; spec.cycles = 1.0; spec.samples = 401;
  const LoopData loop = SimulateLoop(p, spec);
  const double s = p[fit_parameter::kBeta] + p[fit_parameter::kGamma];
  for (int i = 0; i <= 100; i += 10) {  // first quarter period: x rises from 0 to X
    const double z = p[fit_parameter::kA] / s * (1 - std::exp(-s * loop.displacement[i]));
    EXPECT_NEAR(loop.force[i] / p[fit_parameter::kStiffness], z, 1e-9) << i;
  }
}

TEST(SyntheticLoops, FirstLoadingBranchMatchesClosedFormN2) {
  const SharedVector p = Spring(2.0, 5000, 15000);
  SyntheticLoopSpec spec;
  spec.amplitude = 0.02; spec.frequency = 2.0; spec.cycles = 1.0; spec.samples = 401;
  const LoopData loop = SimulateLoop(p, spec);
  const double s = p[fit_parameter::kBeta] + p[fit_parameter::kGamma];
  for (int i = 0; i <= 100; i += 10) {
    const double z = std::sqrt(p[fit_parameter::kA] / s) * std::tanh(std::sqrt(p[fit_parameter::kA] * s) * loop.displacement[i]);
    EXPECT_NEAR(loop.force[i] / p[fit_parameter::kStiffness], z, 1e-9) << i;
  }
}

TEST(SyntheticLoops, NoiseHasStatedSizeAndIsReproducible) {
  SharedVector p = Spring(1.0, 60, 140);
  p[fit_parameter::kAlpha] = 0.5;
  SyntheticLoopSpec spec;
  spec.samples = 4000;
  const LoopData clean = SimulateLoop(p, spec);
  spec.force_noise = 0.01;
  spec.seed = 7;
  const LoopData noisy = SimulateLoop(p, spec);
  const LoopData again = SimulateLoop(p, spec);
  double range = 0, sum2 = 0;
  double lo = 1e300, hi = -1e300;
  for (size_t i = 0; i < clean.size(); ++i) {
    lo = std::min(lo, clean.force[i]); hi = std::max(hi, clean.force[i]);
    sum2 += std::pow(noisy.force[i] - clean.force[i], 2);
    EXPECT_EQ(noisy.force[i], again.force[i]);
  }
  range = hi - lo;
  EXPECT_NEAR(std::sqrt(sum2 / clean.size()) / range, 0.01, 0.0006);
}

}  // namespace
}  // namespace halfcar
