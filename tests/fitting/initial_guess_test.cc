#include "fitting/initial_guess.h"

#include <gtest/gtest.h>

#include "fitting/synthetic_loops.h"

namespace halfcar {
namespace {

TEST(InitialGuess, CandidatesAreSortedBoundedAndHonourFixedValues) {
  SharedVector p{};
  p[fit_parameter::kStiffness] = 20000; p[fit_parameter::kAlpha] = 0.5; p[fit_parameter::kDamping] = 300; p[fit_parameter::kA] = 1;
  p[fit_parameter::kBeta] = 50; p[fit_parameter::kGamma] = 150; p[fit_parameter::kN] = 1; p[fit_parameter::kForceOffset] = 0;
  SyntheticLoopSpec spec;
  spec.samples = 600;
  const std::vector<LoopData> loops = {SimulateLoop(p, spec)};
  FitOptions o;
  o.fixed[fit_parameter::kN] = 1.0;
  const auto c = GridInitialGuesses(loops, o, 5);
  ASSERT_EQ(c.size(), 5u);
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].parameters[fit_parameter::kN], 1.0);
    EXPECT_EQ(c[i].parameters[fit_parameter::kA], 1.0);  // default gauge
    EXPECT_GE(c[i].parameters[fit_parameter::kAlpha], 0.0);
    EXPECT_LE(c[i].parameters[fit_parameter::kAlpha], 1.0);
    if (i > 0) {
      EXPECT_LE(c[i - 1].cost, c[i].cost);
    }
  }
  // The best candidate already explains most of the force: its cost is far below that of
  // a zero force model.
  double ss = 0;
  for (double f : loops[0].force) ss += f * f;
  EXPECT_LT(c[0].cost, 0.05 * 0.5 * ss);
}

}  // namespace
}  // namespace halfcar
