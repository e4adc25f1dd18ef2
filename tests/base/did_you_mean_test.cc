// The closest name to a misspelt one, by edit distance.
#include "base/did_you_mean.h"

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);  // the textbook pair
  EXPECT_EQ(EditDistance("driver", "drivers"), 1u);
  EXPECT_EQ(EditDistance("damper", "damping"), 3u);
  EXPECT_EQ(EditDistance("abc", "abc"), 0u);
}

TEST(ClosestName, SuggestsTheNearestNameThatExists) {
  const std::vector<std::string> fields = {"/vehicle/front/damping", "/vehicle/front/stiffness",
                                           "/vehicle/rear/damping"};
  EXPECT_EQ(ClosestName("/vehicle/front/damper", fields), "/vehicle/front/damping");
  EXPECT_EQ(ClosestName("/vehicle/rear/dampin", fields), "/vehicle/rear/damping");
  const std::vector<std::string> metrics = {"/comfort/cg/total_value", "/comfort/driver/total_value"};
  EXPECT_EQ(ClosestName("/comfort/drivers/total_value", metrics), "/comfort/driver/total_value");
  // Nothing near: no suggestion rather than a wild one.
  EXPECT_EQ(ClosestName("/performance", metrics), std::nullopt);
  EXPECT_EQ(DidYouMean("/performance", metrics), "");
  EXPECT_EQ(DidYouMean("/comfort/drivers/total_value", metrics),
            "did you mean \"/comfort/driver/total_value\"?");
  // The name itself is no suggestion.
  EXPECT_EQ(ClosestName("/comfort/cg/total_value", {"/comfort/cg/total_value"}), std::nullopt);
}

}  // namespace
}  // namespace halfcar
