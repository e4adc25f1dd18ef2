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

TEST(ParallelFor, VisitsEveryIndexOnce) {
  std::vector<std::atomic<int>> hits(1000);
  ParallelFor(1000, 3, [&](long i) { ++hits[static_cast<size_t>(i)]; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  ParallelFor(0, 2, [&](long) { FAIL(); });
}

TEST(ParallelFor, RethrowsTheFirstError) {
  EXPECT_THROW(ParallelFor(100, 2,
                           [](long i) {
                             if (i == 17) throw std::runtime_error("boom");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace halfcar
