#include "study/sweep.h"

#include <atomic>
#include <stdexcept>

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

}  // namespace
}  // namespace halfcar
