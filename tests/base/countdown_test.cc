#include "base/countdown.h"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

using std::chrono::milliseconds;

// The last Add ends the wait at once: with a period of an hour, a wait that lasted to the end
// of a period would never return within the test, and no report is made.
TEST(Countdown, TheLastItemEndsTheWaitAtOnce) {
  Countdown countdown(5);
  std::thread worker([&] {
    for (int i = 0; i < 5; ++i) countdown.Add(1);
  });
  int reports = 0;
  countdown.Wait(std::chrono::hours(1), [&](int) { ++reports; });
  worker.join();
  EXPECT_EQ(reports, 0);
  EXPECT_EQ(countdown.done(), 5);
}

TEST(Countdown, StopEndsTheWaitBeforeTheTotal) {
  Countdown countdown(10);
  std::thread worker([&] {
    countdown.Add(3);
    countdown.Stop();
  });
  countdown.Wait(std::chrono::hours(1), [](int) {});
  worker.join();
  EXPECT_EQ(countdown.done(), 3);
}

// While work is outstanding, reports come every period with the count so far: the worker adds
// its second item only after the first report saw the first one.
TEST(Countdown, ReportsTheCountEveryPeriodMeanwhile) {
  Countdown countdown(2);
  std::atomic<bool> reported_one{false};
  std::vector<int> seen;
  std::thread worker([&] {
    countdown.Add(1);
    while (!reported_one.load()) std::this_thread::sleep_for(milliseconds(1));
    countdown.Add(1);
  });
  countdown.Wait(milliseconds(2), [&](int done) {
    seen.push_back(done);
    if (done == 1) reported_one = true;
  });
  worker.join();
  ASSERT_FALSE(seen.empty());
  for (int done : seen) EXPECT_LE(done, 1);
  EXPECT_EQ(seen.back(), 1);
  EXPECT_EQ(countdown.done(), 2);
}

// Already over: no wait at all.
TEST(Countdown, NothingToWaitFor) {
  Countdown none(0);
  int reports = 0;
  none.Wait(std::chrono::hours(1), [&](int) { ++reports; });
  EXPECT_EQ(reports, 0);
}

}  // namespace
}  // namespace halfcar
