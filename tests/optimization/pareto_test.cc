#include <cmath>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "optimization/optimizer.h"
#include "optimization/pareto_front.h"
#include "test_problems.h"

namespace halfcar {
namespace {

using testing::AnalyticFrontF2;
using testing::AnalyticFrontHypervolume;
using testing::TwoParabolas;

// Every point on f2 = (sqrt f1 - 2)^2, the front spanning f1 in [0, 4] up to `coverage`,
// hypervolume below the analytic one by at most the staircase gap, knee near f1 = 1.
void ExpectAnalyticFront(const ParetoResult& result, double tolerance, double coverage,
                         int min_points) {
  ASSERT_TRUE(result.success) << result.message;
  ASSERT_GE(static_cast<int>(result.objectives.size()), min_points) << result.message;
  double lowest = INFINITY, highest = -INFINITY;
  for (size_t i = 0; i < result.objectives.size(); ++i) {
    const Eigen::VectorXd& f = result.objectives[i];
    EXPECT_NEAR(f[1], AnalyticFrontF2(std::max(f[0], 0.0)), tolerance) << "point " << i;
    EXPECT_NEAR(result.x[i][1], 0, std::sqrt(tolerance));
    if (i > 0) {
      EXPECT_GT(f[0], result.objectives[i - 1][0]);  // sorted, non-dominated
    }
    lowest = std::min(lowest, f[0]);
    highest = std::max(highest, f[0]);
  }
  EXPECT_LT(lowest, coverage);
  EXPECT_GT(highest, 4 - coverage);
  const Eigen::Vector2d reference = result.reference_point;
  // Independent route: midpoint quadrature over f1 of (r2 - lowest f2 among points with a
  // smaller f1), by brute force.
  const int slices = 20000;
  double quadrature = 0;
  for (int s = 0; s < slices; ++s) {
    const double a = (s + 0.5) * reference[0] / slices;
    double lowest_f2 = reference[1];
    for (const Eigen::VectorXd& f : result.objectives) {
      if (f[0] <= a) lowest_f2 = std::min(lowest_f2, f[1]);
    }
    quadrature += (reference[1] - lowest_f2) * reference[0] / slices;
  }
  EXPECT_NEAR(result.hypervolume, quadrature, 2e-3 * quadrature);
  // Below the continuous front's value, and close to it.
  const double analytic = AnalyticFrontHypervolume(reference);
  EXPECT_LT(result.hypervolume, analytic + 1e-6);
  EXPECT_GT(result.hypervolume, 0.9 * analytic);
  ASSERT_GE(result.knee, 0);
  EXPECT_NEAR(result.objectives[result.knee][0], 1, 0.6);
}

TEST(ComputeParetoFront, EpsilonConstraintWithIpoptOnAnalyticFront) {
  ParetoOptions options;
  options.points = 15;
  const ParetoResult result = ComputeParetoFront(TwoParabolas(), options);
  ExpectAnalyticFront(result, 1e-5, 1e-6, 15);
  // Anchors exactly at the ends: reference is nadir + 10 % of the range.
  EXPECT_NEAR(result.reference_point[0], 4.4, 1e-4);
  EXPECT_NEAR(result.reference_point[1], 4.4, 1e-4);
  EXPECT_EQ(result.failed_evaluations, 0);
}

TEST(ComputeParetoFront, EpsilonConstraintWithSlsqp) {
  ParetoOptions options;
  options.points = 10;
  options.optimizer.library = "nlopt";
  options.optimizer.algorithm = "LD_SLSQP";
  ExpectAnalyticFront(ComputeParetoFront(TwoParabolas(), options), 1e-4, 1e-4, 10);
}

TEST(ComputeParetoFront, WeightedSumOnAnalyticFront) {
  ParetoOptions options;
  options.method = ParetoMethod::kWeightedSum;
  options.points = 12;
  ExpectAnalyticFront(ComputeParetoFront(TwoParabolas(), options), 1e-5, 1e-6, 12);
}

TEST(ComputeParetoFront, Nsga2OnAnalyticFrontIsReproducible) {
  ParetoOptions options;
  options.method = ParetoMethod::kNsga2;
  options.points = 40;
  options.generations = 150;
  options.seed = 11;
  const ParetoResult result = ComputeParetoFront(TwoParabolas(), options);
  ExpectAnalyticFront(result, 2e-2, 0.1, 20);
  EXPECT_EQ(result.evaluations_used, 40 * 151);
  const ParetoResult again = ComputeParetoFront(TwoParabolas(), options);
  EXPECT_EQ(again.hypervolume, result.hypervolume);
}

TEST(ComputeParetoFront, ConstraintsAndMaximizedObjective) {
  // Maximize -f2 instead of minimizing f2, and cap x0 <= 1.5 through a metric: the front
  // ends at f1 = 2.25.
  Problem problem = TwoParabolas();
  const auto evaluate = problem.evaluate;
  problem.metric_names = {"/f1", "/minus_f2", "/x0"};
  problem.evaluate = [evaluate](const Eigen::VectorXd& x) {
    ProblemEvaluation e = evaluate(x);
    e.metrics = Eigen::Vector3d(e.metrics[0], -e.metrics[1], x[0]);
    return e;
  };
  problem.objectives[1].maximize = true;
  Constraint cap;
  cap.metric = 2;
  cap.max = 1.5;
  problem.constraints = {cap};
  for (const ParetoMethod method : {ParetoMethod::kEpsilonConstraint, ParetoMethod::kNsga2}) {
    SCOPED_TRACE(ToString(method));
    ParetoOptions options;
    options.method = method;
    options.points = 12;
    options.generations = 80;
    const ParetoResult result = ComputeParetoFront(problem, options);
    ASSERT_TRUE(result.success) << result.message;
    for (size_t i = 0; i < result.objectives.size(); ++i) {
      const Eigen::VectorXd& f = result.objectives[i];
      EXPECT_LE(result.evaluations[i].metrics[2], 1.5 + 1e-5);
      EXPECT_NEAR(-f[1], AnalyticFrontF2(f[0]), method == ParetoMethod::kNsga2 ? 2e-2 : 1e-4);
    }
    EXPECT_NEAR(result.objectives.back()[0], 2.25, method == ParetoMethod::kNsga2 ? 0.2 : 1e-4);
    // The reference point is stated in the objectives' own sense: below the maximized one.
    EXPECT_LT(result.reference_point[1], result.objectives.front()[1]);
  }
}

// Three objectives f_k = |x - a_k|^2: the Pareto set is the triangle of the a_k.
Problem ThreeWells() {
  Problem problem = testing::MakeProblem(
      {testing::Linear("/x0", -1, 2, 0.9), testing::Linear("/x1", -1, 2, -0.5)},
      {"/f1", "/f2", "/f3"}, [](const Eigen::VectorXd& x) {
        const Eigen::Vector2d a(0, 0), b(1, 0), c(0, 1);
        return Eigen::Vector3d((x - a).squaredNorm(), (x - b).squaredNorm(),
                               (x - c).squaredNorm());
      });
  problem.objectives = {Objective{0, false, {}}, Objective{1, false, {}}, Objective{2, false, {}}};
  return problem;
}

TEST(ComputeParetoFront, ThreeObjectivesStayOnTheParetoSet) {
  for (const ParetoMethod method : {ParetoMethod::kEpsilonConstraint, ParetoMethod::kWeightedSum}) {
    SCOPED_TRACE(ToString(method));
    ParetoOptions options;
    options.method = method;
    options.points = 16;
    const ParetoResult result = ComputeParetoFront(ThreeWells(), options);
    ASSERT_TRUE(result.success) << result.message;
    EXPECT_GE(result.x.size(), 8u);
    for (const Eigen::VectorXd& x : result.x) {
      // Inside the triangle x0 >= 0, x1 >= 0, x0 + x1 <= 1.
      EXPECT_GT(x[0], -1e-3);
      EXPECT_GT(x[1], -1e-3);
      EXPECT_LT(x[0] + x[1], 1 + 1e-3);
    }
    EXPECT_GT(result.hypervolume, 0);
    EXPECT_GE(result.knee, 0);
  }
}

TEST(ComputeParetoFront, InvalidOptionsAndProblemsAreRejected) {
  ParetoOptions options;
  options.points = 1;
  try {
    ComputeParetoFront(TwoParabolas(), options);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "ParetoOptions: points: 1 is not allowed (expected an integer in [2, 10000])");
  }
  Problem single = TwoParabolas();
  single.objectives.pop_back();
  EXPECT_THROW(ComputeParetoFront(single, ParetoOptions{}), InputError);
  options = ParetoOptions{};
  options.optimizer.library = "nlopt";
  options.optimizer.algorithm = "XX";
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why.rfind("optimizer/algorithm: ", 0), 0u) << why;
  EXPECT_THROW(ComputeParetoFront(TwoParabolas(), options), std::invalid_argument);
}

}  // namespace
}  // namespace halfcar
