#include "base/number_rule.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(NumberRule, NothingNonFiniteIsAdmittedEvenByAny) {
  for (const NumberRule& rule : {NumberRule::Any(), NumberRule::AtLeast(0), NumberRule::Count(-kInf)}) {
    EXPECT_FALSE(rule.Admits(kNaN));
    EXPECT_FALSE(rule.Admits(kInf));
    EXPECT_FALSE(rule.Admits(-kInf));
  }
  EXPECT_TRUE(NumberRule::Any().Admits(-1e308));
  EXPECT_TRUE(NumberRule::Any().Admits(0.0));
}

TEST(NumberRule, ClosedEndsAdmitTheBoundOpenEndsDoNot) {
  const NumberRule closed = NumberRule::Closed(0, 1);
  EXPECT_TRUE(closed.Admits(0));
  EXPECT_TRUE(closed.Admits(1));
  EXPECT_FALSE(closed.Admits(-1e-300));
  EXPECT_FALSE(closed.Admits(std::nextafter(1.0, 2.0)));

  const NumberRule left_open{0, 1, true, false};  // (0, 1]
  EXPECT_FALSE(left_open.Admits(0));
  EXPECT_TRUE(left_open.Admits(std::numeric_limits<double>::denorm_min()));
  EXPECT_TRUE(left_open.Admits(1));

  const NumberRule right_open{0, 1, false, true};  // [0, 1)
  EXPECT_TRUE(right_open.Admits(0));
  EXPECT_FALSE(right_open.Admits(1));
  EXPECT_TRUE(right_open.Admits(std::nextafter(1.0, 0.0)));

  EXPECT_FALSE(NumberRule::Positive().Admits(0));
  EXPECT_FALSE(NumberRule::Positive().Admits(-0.0));
  EXPECT_TRUE(NumberRule::NonNegative().Admits(0));
  EXPECT_TRUE(NumberRule::NonNegative().Admits(-0.0));  // -0 == 0
  EXPECT_FALSE(NumberRule::NonNegative().Admits(-1e-300));
  EXPECT_TRUE(NumberRule::AtLeast(1).Admits(1));
  EXPECT_FALSE(NumberRule::AtLeast(1).Admits(0.999));
}

TEST(NumberRule, IntegerRulesAdmitWholeNumbersInRange) {
  const NumberRule count = NumberRule::Count(1, 64);
  EXPECT_TRUE(count.Admits(1));
  EXPECT_TRUE(count.Admits(64));
  EXPECT_TRUE(count.Admits(3.0));
  EXPECT_FALSE(count.Admits(0));
  EXPECT_FALSE(count.Admits(65));
  EXPECT_FALSE(count.Admits(2.5));
  EXPECT_FALSE(count.Admits(1 + 1e-15));
  EXPECT_TRUE(NumberRule::Count(2).Admits(1e15));  // unbounded above
  EXPECT_TRUE(NumberRule::Count(-kInf, kInf).Admits(-7));
  EXPECT_FALSE(NumberRule::Count(-kInf, kInf).Admits(-7.5));
}

TEST(NumberRule, DescribeStatesKindAndRange) {
  EXPECT_EQ(NumberRule::Any().Describe(), "a finite number");
  EXPECT_EQ(NumberRule::Positive().Describe(), "a finite number > 0");
  EXPECT_EQ(NumberRule::NonNegative().Describe(), "a finite number >= 0");
  EXPECT_EQ(NumberRule::AtLeast(1).Describe(), "a finite number >= 1");
  EXPECT_EQ(NumberRule::Closed(0, 1).Describe(), "a finite number in [0, 1]");
  EXPECT_EQ((NumberRule{0, 1, true, false}).Describe(), "a finite number in (0, 1]");
  EXPECT_EQ((NumberRule{0, 1, false, true}).Describe(), "a finite number in [0, 1)");
  EXPECT_EQ((NumberRule{-1, 1, true, true}).Describe(), "a finite number in (-1, 1)");
  EXPECT_EQ((NumberRule{-kInf, 5, false, false}).Describe(), "a finite number <= 5");
  EXPECT_EQ((NumberRule{-kInf, 5, false, true}).Describe(), "a finite number < 5");
  EXPECT_EQ((NumberRule{2, kInf, true, false}).Describe(), "a finite number > 2");
  EXPECT_EQ(NumberRule::Closed(1e-15, 1e-2).Describe(), "a finite number in [1e-15, 0.01]");
  EXPECT_EQ(NumberRule::Count(1, 64).Describe(), "an integer in [1, 64]");
  EXPECT_EQ(NumberRule::Count(2).Describe(), "an integer >= 2");
  EXPECT_EQ(NumberRule::Count(-kInf, kInf).Describe(), "an integer");
  EXPECT_EQ(NumberRule::Count(0, 1024).Describe(), "an integer in [0, 1024]");
}

TEST(NotAllowed, OneLineNameValueAndRule) {
  EXPECT_EQ(NotAllowed("starts", "0", "an integer in [1, 1000]"),
            "starts: 0 is not allowed (expected an integer in [1, 1000])");
  EXPECT_EQ(NotAllowed("bounds/n", "[3, 2]", "lower < upper"),
            "bounds/n: [3, 2] is not allowed (expected lower < upper)");
}

TEST(CheckSetting, AdmittedValuesLeaveWhyUntouched) {
  std::string why = "unchanged";
  EXPECT_TRUE(CheckSetting("damping", 0.5, {0, 1, true, false}, &why));
  EXPECT_EQ(why, "unchanged");
  EXPECT_TRUE(CheckSetting("damping", 0.5, NumberRule::Positive(), nullptr));
}

TEST(CheckSetting, RejectedValuesAreNamedWithTheirShortestExactText) {
  std::string why;
  EXPECT_FALSE(CheckSetting("anderson_mixing", 1.5, {0, 1, true, false}, &why));
  EXPECT_EQ(why, "anderson_mixing: 1.5 is not allowed (expected a finite number in (0, 1])");
  // 0.1 + 0.2 is not 0.3: the message must show the value that was rejected, all digits.
  EXPECT_FALSE(CheckSetting("tolerance", 0.1 + 0.2, NumberRule::Closed(0, 0.3), &why));
  EXPECT_EQ(why,
            "tolerance: 0.30000000000000004 is not allowed (expected a finite number in [0, "
            "0.3])");
  EXPECT_FALSE(CheckSetting("starts", 0, NumberRule::Count(1, 1000), &why));
  EXPECT_EQ(why, "starts: 0 is not allowed (expected an integer in [1, 1000])");
  EXPECT_FALSE(CheckSetting("jitter", kNaN, NumberRule::Any(), &why));
  EXPECT_EQ(why, "jitter: NaN is not allowed (expected a finite number)");
  EXPECT_FALSE(CheckSetting("duration", -kInf, NumberRule::Positive(), &why));
  EXPECT_EQ(why, "duration: -Inf is not allowed (expected a finite number > 0)");
  EXPECT_FALSE(CheckSetting("duration", -1, NumberRule::Positive(), nullptr));  // no crash
}

TEST(Invalid, SetsTheMessageWhenAskedAndAlwaysFails) {
  std::string why;
  EXPECT_FALSE(Invalid(&why, "points: 1 is not allowed (expected an integer in [2, 10000])"));
  EXPECT_EQ(why, "points: 1 is not allowed (expected an integer in [2, 10000])");
  EXPECT_FALSE(Invalid(nullptr, "ignored"));
}

}  // namespace
}  // namespace halfcar
