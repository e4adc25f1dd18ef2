#include "study/design_numbering.h"

#include <map>
#include <string>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(DesignNumbering, NumbersKeysInTheOrderFirstSeen) {
  DesignNumbering n;
  EXPECT_EQ(n.size(), 0);
  EXPECT_EQ(n.NumberOf("{\"a\":1}"), 0);
  EXPECT_EQ(n.NumberOf("{\"a\":2}"), 1);
  EXPECT_EQ(n.NumberOf("{\"a\":1}"), 0);
  EXPECT_EQ(n.NumberOf(""), 2);
  EXPECT_EQ(n.NumberOf(std::string("\0x", 2)), 3);  // keys are bytes, not C strings
  EXPECT_EQ(n.NumberOf(std::string("\0y", 2)), 4);
  EXPECT_EQ(n.NumberOf(""), 2);
  EXPECT_EQ(n.size(), 5);
}

// Many keys (the table grows several times): every number as a map of the keys themselves
// gives it, asked again in another order.
TEST(DesignNumbering, ManyKeysKeepTheirNumbersAsTheTableGrows) {
  DesignNumbering n;
  std::map<std::string, long> expected;
  const long count = 120000;
  for (long i = 0; i < count; ++i) {
    const std::string key = "{\"design\":" + std::to_string((i * 7919) % count) + "}";
    const long number = n.NumberOf(key);
    const auto [it, inserted] = expected.emplace(key, static_cast<long>(expected.size()));
    ASSERT_EQ(number, it->second) << i;
  }
  EXPECT_EQ(n.size(), count);
  for (long i = count; i-- > 0;) {
    const std::string key = "{\"design\":" + std::to_string(i) + "}";
    ASSERT_EQ(n.NumberOf(key), expected.at(key)) << i;
  }
  EXPECT_EQ(n.NumberOf("{\"design\":-1}"), count);
}

// Two numberings (two evaluators) are independent.
TEST(DesignNumbering, EachHasItsOwnNumbers) {
  DesignNumbering a, b;
  EXPECT_EQ(a.NumberOf("x"), 0);
  EXPECT_EQ(a.NumberOf("y"), 1);
  EXPECT_EQ(b.NumberOf("y"), 0);
  EXPECT_EQ(b.NumberOf("x"), 1);
}

}  // namespace
}  // namespace halfcar
