#include "base/parallel_for.h"

#include <atomic>
#include <chrono>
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
  // One thread: nothing after the failing index is handed out.
  long calls = 0;
  EXPECT_THROW(ParallelFor(100000, 1,
                           [&](long i) {
                             ++calls;
                             if (i == 17) throw std::runtime_error("boom");
                           }),
               std::runtime_error);
  EXPECT_EQ(calls, 18);
  // Two threads: the other one may take a few more indices while the exception is thrown
  // and caught (the first throw of a process can take a millisecond), but not the rest. Each
  // of its items takes 1 ms, so the 1,000 allowed give the catch a second; with trivial
  // items it could finish all 100,000 in that millisecond, and did on a busy machine.
  std::atomic<long> shared_calls{0};
  EXPECT_THROW(ParallelFor(100000, 2,
                           [&](long i) {
                             ++shared_calls;
                             if (i == 17) throw std::runtime_error("boom");
                             std::this_thread::sleep_for(std::chrono::milliseconds(1));
                           }),
               std::runtime_error);
  EXPECT_LT(shared_calls.load(), 1000);
}

}  // namespace
}  // namespace halfcar
