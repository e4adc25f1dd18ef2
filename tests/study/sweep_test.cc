#include "study/sweep.h"

#include <gtest/gtest.h>

namespace halfcar {
namespace {

StudySpec TwoVariables(bool grid) {
  StudySpec s;
  s.grid = grid;
  s.variables.resize(2);
  s.variables[0].values = {1, 2, 3};
  s.variables[1].values = grid ? std::vector<double>{10, 20} : std::vector<double>{10, 20, 30};
  return s;
}

TEST(SweepPoints, GridIsTheCartesianProductLastFastest) {
  const auto p = SweepPoints(TwoVariables(true));
  const std::vector<std::vector<double>> expected = {{1, 10}, {1, 20}, {2, 10}, {2, 20}, {3, 10}, {3, 20}};
  EXPECT_EQ(p, expected);
}

TEST(SweepPoints, PointsZipTheLists) {
  const auto p = SweepPoints(TwoVariables(false));
  const std::vector<std::vector<double>> expected = {{1, 10}, {2, 20}, {3, 30}};
  EXPECT_EQ(p, expected);
}

TEST(SweepPoints, AnyRangeIsThatSliceOfAllPoints) {
  StudySpec s = TwoVariables(true);
  s.variables.resize(3);
  s.variables[2].values = {-1, -2, -3, -4};
  ASSERT_EQ(SweepPointCount(s), 24);
  // All points by the odometer (last variable fastest), then every slice against them.
  std::vector<std::vector<double>> all;
  for (double a : s.variables[0].values) {
    for (double b : s.variables[1].values) {
      for (double c : s.variables[2].values) all.push_back({a, b, c});
    }
  }
  EXPECT_EQ(SweepPoints(s), all);
  for (long first = 0; first <= 24; first += 5) {
    for (long end = first; end <= 24; end += 7) {
      const std::vector<std::vector<double>> slice(all.begin() + first, all.begin() + end);
      EXPECT_EQ(SweepPoints(s, first, end), slice) << first << ".." << end;
    }
  }
  EXPECT_EQ(SweepPointCount(TwoVariables(false)), 3);
  EXPECT_EQ(SweepPoints(TwoVariables(false), 1, 3),
            (std::vector<std::vector<double>>{{2, 20}, {3, 30}}));
}

}  // namespace
}  // namespace halfcar
