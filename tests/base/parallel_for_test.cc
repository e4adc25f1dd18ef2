#include "base/parallel_for.h"

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(ParallelFor, VisitsEveryIndexOnce) {
  std::vector<std::atomic<int>> hits(1000);
  ParallelFor(1000, 3, [&](long i) { ++hits[static_cast<size_t>(i)]; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  ParallelFor(0, 2, [&](long) { FAIL(); });
}

TEST(ParallelFor, ZeroThreadsMeansAllCoresAndOneThreadRunsInOrder) {
  std::vector<long> order;
  ParallelFor(50, 1, [&](long i) { order.push_back(i); });
  for (long i = 0; i < 50; ++i) EXPECT_EQ(order[static_cast<size_t>(i)], i);
  std::atomic<long> sum{0};
  ParallelFor(100, 0, [&](long i) { sum += i; });
  EXPECT_EQ(sum.load(), 4950);
}

TEST(ParallelFor, RethrowsTheFirstErrorAndStopsHandingOutWork) {
  std::atomic<long> calls{0};
  EXPECT_THROW(ParallelFor(100000, 2,
                           [&](long i) {
                             ++calls;
                             if (i == 17) throw std::runtime_error("boom");
                           }),
               std::runtime_error);
  EXPECT_LT(calls.load(), 100000);
}

}  // namespace
}  // namespace halfcar
