#include "optimization/pareto_front.h"

#include <random>

#include <gtest/gtest.h>
#include <pagmo/utils/hypervolume.hpp>

#include "test_problems.h"

namespace halfcar {
namespace {

std::vector<Eigen::VectorXd> Points(std::initializer_list<std::vector<double>> list) {
  std::vector<Eigen::VectorXd> points;
  for (const auto& p : list) points.push_back(Eigen::Map<const Eigen::VectorXd>(p.data(), p.size()));
  return points;
}

TEST(ParetoFront, DominanceAndFilter) {
  EXPECT_TRUE(Dominates(Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 3)));
  EXPECT_FALSE(Dominates(Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 2)));
  EXPECT_FALSE(Dominates(Eigen::Vector2d(1, 3), Eigen::Vector2d(2, 2)));
  const auto points = Points({{3, 1}, {1, 3}, {2, 2}, {2.5, 2.5}, {1, 3}, {4, 0.5}});
  EXPECT_EQ(NonDominatedSorted(points), (std::vector<int>{1, 2, 0, 5}));
}

TEST(ParetoFront, Hypervolume2DByHand) {
  // Staircase of (1,3), (2,2), (3,1) under (4,4): 3*1 + 2*1 + 1*1 = 6.
  const auto points = Points({{3, 1}, {1, 3}, {2, 2}, {2.5, 2.5}, {5, 0}});
  EXPECT_DOUBLE_EQ(Hypervolume(points, Eigen::Vector2d(4, 4)), 6);
  EXPECT_DOUBLE_EQ(Hypervolume({}, Eigen::Vector2d(4, 4)), 0);
}

TEST(ParetoFront, Hypervolume2DConvergesToContinuousFront) {
  // Samples of f2 = (sqrt f1 - 2)^2: the staircase misses O(1/N) of the analytic area.
  const Eigen::Vector2d reference(4.4, 4.4);
  const double analytic = testing::AnalyticFrontHypervolume(reference);
  EXPECT_NEAR(analytic, 4.4 * 4.4 - 8.0 / 3, 1e-6);  // integral of the front is 8/3
  double previous_gap = INFINITY;
  for (int n : {10, 100, 1000}) {
    std::vector<Eigen::VectorXd> points;
    for (int i = 0; i < n; ++i) {
      const double x = 2.0 * i / (n - 1);
      points.push_back(Eigen::Vector2d(x * x, (x - 2) * (x - 2)));
    }
    const double gap = analytic - Hypervolume(points, reference);
    EXPECT_GT(gap, 0);
    EXPECT_LT(gap, 10.0 / n);
    EXPECT_LT(gap, previous_gap / 5);
    previous_gap = gap;
  }
}

TEST(ParetoFront, Hypervolume3DMatchesPagmo) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Eigen::VectorXd> points;
    std::vector<std::vector<double>> pagmo_points;
    for (int i = 0; i < 40; ++i) {
      // Points near the simplex sum = 1: mostly mutually non-dominated.
      Eigen::Vector3d p(uniform(random), uniform(random), uniform(random));
      p /= p.sum();
      points.push_back(p);
      pagmo_points.push_back({p[0], p[1], p[2]});
    }
    const Eigen::Vector3d reference(1.1, 1.2, 1.3);
    const std::vector<int> front = NonDominatedSorted(points);
    std::vector<std::vector<double>> pagmo_front;
    for (int i : front) pagmo_front.push_back(pagmo_points[i]);
    const double expected = pagmo::hypervolume(pagmo_front).compute({1.1, 1.2, 1.3});
    EXPECT_NEAR(Hypervolume(points, reference), expected, 1e-12);
  }
}

TEST(ParetoFront, Hypervolume3DSingleBoxAndFlatFront) {
  EXPECT_DOUBLE_EQ(Hypervolume(Points({{1, 2, 3}}), Eigen::Vector3d(2, 4, 7)), 1 * 2 * 4);
  // All third objectives equal: the 2-D staircase times the depth.
  EXPECT_DOUBLE_EQ(Hypervolume(Points({{3, 1, 0}, {1, 3, 0}, {2, 2, 0}}), Eigen::Vector3d(4, 4, 2)),
                   12);
}

TEST(ParetoFront, DefaultReferencePoint) {
  const Eigen::VectorXd r = DefaultReferencePoint(Points({{0, 4}, {4, 0}, {1, 1}}));
  EXPECT_DOUBLE_EQ(r[0], 4.4);
  EXPECT_DOUBLE_EQ(r[1], 4.4);
}

TEST(ParetoFront, KneeOfAnalyticFrontIsAtMaximumDistanceToChord) {
  // Normalized front b = (sqrt a - 1)^2: distance to a + b = 1 is sqrt2 (sqrt a - a),
  // largest at a = 1/4, i.e. f1 = 1, x = 1.
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i <= 40; ++i) {
    const double x = 2.0 * i / 40;
    points.push_back(Eigen::Vector2d(x * x, (x - 2) * (x - 2)));
  }
  EXPECT_EQ(KneeIndex(points), 20);
  // 3-D: the point pushed towards the ideal is the knee.
  const auto flat = Points({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3, 0.3, 0.3}, {0.4, 0.4, 0.2}});
  EXPECT_EQ(KneeIndex(flat), 3);
  EXPECT_EQ(KneeIndex(Points({{1, 0}, {0, 1}})), -1);
}

}  // namespace
}  // namespace halfcar
