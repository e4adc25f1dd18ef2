#include "optimization/output_space_mapping.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_problems.h"

namespace halfcar {
namespace {

using testing::ConstrainedQuadratic;

OptimizerOptions Slsqp() {
  OptimizerOptions options;
  options.library = "nlopt";
  options.algorithm = "LD_SLSQP";
  options.relative_tolerance = 1e-10;
  return options;
}

// ConstrainedQuadratic's metrics (f, x0 + x1, x0 - x1) with a known smooth bias: the "truth"
// adds 0.2 to the objective and 0.3 + 0.1 s to the sum s. Its constraint s + 0.3 + 0.1 s <= 2
// is active at s* = 1.7 / 1.1, and the truth's optimum is the projection of (2, 1) on the
// line x0 + x1 = s*: the bias's gradient is parallel to the constraint's, so the fixed point
// of the mapping is the truth's optimum, not only a design the truth finds feasible.
TruthValue BiasedTruth(const Eigen::VectorXd& x, double standard_error) {
  TruthValue t;
  t.ok = true;
  const double s = x[0] + x[1];
  t.metrics = Eigen::Vector3d(std::pow(x[0] - 2, 2) + std::pow(x[1] - 1, 2) + 0.2, s + 0.3 + 0.1 * s,
                              std::nan(""));
  t.standard_error = Eigen::Vector3d::Constant(standard_error);
  return t;
}

TEST(OutputSpaceMapping, ConvergesToTheTruthsOptimumUnderASmoothBias) {
  const Problem problem = ConstrainedQuadratic();
  const OptimizationResult linear = Optimize(problem, Slsqp());
  ASSERT_TRUE(linear.success) << linear.message;
  // The model's optimum (1.5, 0.5) violates the truth's constraint: 1.1 * 2 + 0.3 = 2.5 > 2.
  EXPECT_NEAR(linear.x[0], 1.5, 1e-6);
  int calls = 0;
  const MappingResult r = CorrectByOutputSpaceMapping(
      problem, Slsqp(), linear,
      [&](const Eigen::VectorXd& x) {
        ++calls;
        return BiasedTruth(x, 1e-7);
      },
      30);
  ASSERT_TRUE(r.settled) << r.message;
  const double s = 1.7 / 1.1, shift = (3 - s) / 2;
  const MappingIterate& chosen = r.iterates[static_cast<size_t>(r.chosen)];
  EXPECT_NEAR(chosen.x[0], 2 - shift, 1e-6);
  EXPECT_NEAR(chosen.x[1], 1 - shift, 1e-6);
  // The truth's constraint is met (active) and its objective is the truth's optimum.
  EXPECT_NEAR(chosen.truth.metrics[1], 2.0, 1e-6);
  EXPECT_NEAR(chosen.truth.metrics[0], 2 * shift * shift + 0.2, 1e-6);
  // A contraction of 0.1 per iterate (s_{k+1} = 1.7 - 0.1 s_k): from |s_0 - s*| = 0.45 to
  // 1e-7 takes about 7 iterates.
  EXPECT_GE(r.iterates.size(), 5u);
  EXPECT_LE(r.iterates.size(), 10u);
  EXPECT_EQ(calls, static_cast<int>(r.iterates.size()));
  // Iterate 0 is the model's optimum, uncorrected; later ones carry the bias of the one before.
  EXPECT_EQ(r.iterates[0].bias.norm(), 0.0);
  EXPECT_NEAR(r.iterates[1].bias[1], 0.3 + 0.1 * 2.0, 1e-6);
  EXPECT_NEAR(r.iterates[1].bias[0], 0.2, 1e-9);
  EXPECT_EQ(r.iterates[1].bias[2], 0.0);  // the truth gives no x0 - x1
  // The model's own values at each iterate, not the corrected ones.
  for (const MappingIterate& it : r.iterates) {
    EXPECT_NEAR(it.model.metrics[1], it.x[0] + it.x[1], 1e-12);
  }
}

TEST(OutputSpaceMapping, AnUnbiasedTruthSettlesAtOnceOnTheModelsOptimum) {
  const Problem problem = ConstrainedQuadratic();
  const OptimizationResult linear = Optimize(problem, Slsqp());
  const MappingResult r = CorrectByOutputSpaceMapping(
      problem, Slsqp(), linear,
      [&](const Eigen::VectorXd& x) {
        TruthValue t;
        t.ok = true;
        t.metrics = problem.evaluate(x).metrics;
        t.standard_error = Eigen::Vector3d::Constant(1e-6);
        return t;
      },
      5);
  EXPECT_TRUE(r.settled) << r.message;
  EXPECT_EQ(r.iterates.size(), 2u);
  EXPECT_NEAR(r.iterates.back().x[0], linear.x[0], 1e-5);
}

TEST(OutputSpaceMapping, ALoopThatDoesNotSettleKeepsTheBestSimulatedFeasibleDesign) {
  const Problem problem = ConstrainedQuadratic();
  const OptimizationResult linear = Optimize(problem, Slsqp());
  // Two iterates only, an exact truth: it cannot settle; iterate 0 is infeasible in truth,
  // iterates 1 and 2 are feasible (s_1 = 1.5, s_2 = 1.55 give 1.95 and 2.005 > 2: only 1).
  const MappingResult r = CorrectByOutputSpaceMapping(
      problem, Slsqp(), linear, [](const Eigen::VectorXd& x) { return BiasedTruth(x, 0.0); }, 2);
  EXPECT_FALSE(r.settled);
  ASSERT_EQ(r.iterates.size(), 3u);
  EXPECT_NEAR(r.iterates[1].x[0] + r.iterates[1].x[1], 1.5, 1e-6);
  EXPECT_NEAR(r.iterates[2].x[0] + r.iterates[2].x[1], 1.55, 1e-6);
  EXPECT_EQ(r.chosen, 1);
  EXPECT_NE(r.message.find("did not settle"), std::string::npos) << r.message;
}

TEST(OutputSpaceMapping, AFailedTruthEndsTheLoopAndSaysWhy) {
  const Problem problem = ConstrainedQuadratic();
  const OptimizationResult linear = Optimize(problem, Slsqp());
  int calls = 0;
  const MappingResult r = CorrectByOutputSpaceMapping(
      problem, Slsqp(), linear,
      [&](const Eigen::VectorXd& x) {
        if (++calls == 2) return TruthValue{false, "a realization diverged", {}, {}};
        return BiasedTruth(x, 1e-7);
      },
      5);
  EXPECT_FALSE(r.settled);
  // The failed iterate is kept, with its design and why, and never chosen.
  ASSERT_EQ(r.iterates.size(), 2u);
  EXPECT_FALSE(r.iterates[1].truth.ok);
  EXPECT_EQ(r.iterates[1].truth.reason, "a realization diverged");
  EXPECT_EQ(r.chosen, 0);
  EXPECT_EQ(calls, 2);
  EXPECT_NE(r.message.find("a realization diverged"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("does not meet the constraints"), std::string::npos) << r.message;
}

TEST(OutputSpaceMapping, WithoutADesignToStartFromNoTruthIsAskedFor) {
  const Problem problem = ConstrainedQuadratic();
  OptimizationResult none;
  none.message = "no feasible start";
  int calls = 0;
  const MappingResult r = CorrectByOutputSpaceMapping(
      problem, Slsqp(), none, [&](const Eigen::VectorXd& x) { ++calls; return BiasedTruth(x, 0.0); }, 5);
  EXPECT_EQ(calls, 0);
  EXPECT_FALSE(r.settled);
  ASSERT_EQ(r.iterates.size(), 1u);
  EXPECT_NE(r.message.find("no design to start from"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace halfcar
