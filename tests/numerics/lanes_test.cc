// Lanes: every helper gives in each lane what its double overload gives, signed zeros, NaN and
// infinities included, so that code written for both computes the same bits.
#include "numerics/lanes.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bitwise equality (NaN == NaN of the same bits, -0 != +0).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const double kValues[] = {-2.5, -0.0, 0.0, 1e-310, 3.0, -kInf, kInf, 7.25, -1e300, 0.5, 1.0, -1.0};

TEST(Lanes, EachHelperMatchesItsDoubleOverloadInEveryLane) {
  constexpr int n = sizeof(kValues) / sizeof(kValues[0]);
  for (int start = 0; start + kLanes <= n; ++start) {
    const Lanes x{kValues[start], kValues[start + 1], kValues[start + 2], kValues[start + 3]};
    const Lanes y{kValues[n - 1 - start], kValues[n - 2 - start], kValues[n - 3 - start],
                  kValues[n - 4 - start]};
    const Lanes abs = Abs(x), sign = Sign(x), pow = Pow(Abs(x), 1.7);
    const Lanes chosen = Select(x < y, x, y), count = OneWhere(Or(x < y, AndNot(x > 0.0, y > 0.0)));
    const LaneMask bad = NonFinite(x);
    for (int l = 0; l < kLanes; ++l) {
      const double xs = x[l], ys = y[l];
      EXPECT_TRUE(SameBits(abs[l], Abs(xs))) << xs;
      EXPECT_TRUE(SameBits(sign[l], Sign(xs))) << xs;
      EXPECT_TRUE(SameBits(pow[l], Pow(Abs(xs), 1.7))) << xs;
      EXPECT_TRUE(SameBits(chosen[l], Select(xs < ys, xs, ys))) << xs << " " << ys;
      EXPECT_TRUE(SameBits(count[l], OneWhere(Or(xs < ys, AndNot(xs > 0.0, ys > 0.0)))));
      EXPECT_EQ(bad[l] != 0, NonFinite(xs)) << xs;
    }
  }
}

TEST(Lanes, TheDoubleOverloadsAreTheDirectExpressions) {
  EXPECT_TRUE(SameBits(Abs(-0.0), -0.0));  // x < 0 ? -x : x keeps -0
  EXPECT_EQ(Abs(-3.0), 3.0);
  EXPECT_EQ(Sign(-0.0), 0.0);
  EXPECT_EQ(Sign(-1e-310), -1.0);
  EXPECT_EQ(Sign(kNaN), 0.0);
  EXPECT_EQ(Sign(kInf), 1.0);
  EXPECT_TRUE(NonFinite(kNaN));
  EXPECT_TRUE(NonFinite(-kInf));
  EXPECT_FALSE(NonFinite(1e308));
  EXPECT_EQ(Pow(2.0, 0.5), std::sqrt(2.0));
}

TEST(Lanes, NaNIsFlaggedAndMasksCombineLaneByLane) {
  const Lanes x{kNaN, 1.0, -kInf, 0.0};
  const LaneMask bad = NonFinite(x);
  EXPECT_NE(bad[0], 0);
  EXPECT_EQ(bad[1], 0);
  EXPECT_NE(bad[2], 0);
  EXPECT_EQ(bad[3], 0);
  EXPECT_TRUE(Any(bad));
  EXPECT_FALSE(Any(NonFinite(Broadcast(2.0))));
  const Lanes sign = Sign(x);
  EXPECT_EQ(sign[0], 0.0);
  EXPECT_EQ(sign[2], -1.0);
}

TEST(LaneAllocator, GivesTheAlignmentAvxCodeAssumes) {
  std::vector<Lanes, LaneAllocator<Lanes>> v;
  for (int n = 1; n < 40; n += 7) {
    v.assign(static_cast<size_t>(n), Broadcast(1.0));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kLaneAlignment, 0u) << n;
  }
}

}  // namespace
}  // namespace halfcar
