#pragma once
// A test that cannot run here (gnuplot missing, not root) is skipped, except in a build that
// requires every component (HALFCAR_REQUIRE_ALL, as CI configures): there a test left out
// fails, naming why.
#include <gtest/gtest.h>

#ifdef HALFCAR_REQUIRE_ALL
#define HALFCAR_SKIP_TEST(why) \
  FAIL() << "HALFCAR_REQUIRE_ALL: this test would be skipped: " << why
#else
#define HALFCAR_SKIP_TEST(why) GTEST_SKIP() << why
#endif
