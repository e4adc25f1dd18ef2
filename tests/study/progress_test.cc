#include "study/progress.h"

#include <chrono>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Progress, QuickRunsPrintNothing) {
  ::testing::internal::CaptureStderr();
  Progress progress("sweep", 10, true);
  for (long done = 1; done <= 10; ++done) progress.Update(done, 0, 1.5);
  progress.Finish(10, 0);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// One sleep past the first second serves all cases: several reporters started together,
// each then probed in its own way.
TEST(Progress, AfterTheFirstSecondAtMostOneLinePerSecondAndAFinalLine) {
  Progress with_total("sweep", 10, true);
  Progress unknown_total("optimize", 0, true);
  Progress infeasible("pareto", 0, true);
  Progress disabled("sweep", 10, false);
  Progress never_updated("sweep", 10, true);
  ::testing::internal::CaptureStderr();
  with_total.Update(1, 0, 2.0);  // within the first second: silent
  const std::string early = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(early, "");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));

  ::testing::internal::CaptureStderr();
  with_total.Update(3, 1, 2.5);
  with_total.Update(4, 1, 2.25);  // less than a second after the last line: dropped
  with_total.Finish(10, 2);
  const std::vector<std::string> lines = Lines(::testing::internal::GetCapturedStderr());
  ASSERT_EQ(lines.size(), 2u);
  // 3 of 10 done after ~1.1 s: ETA = elapsed * 7 / 3 rounded up, at least 3 s.
  std::smatch m;
  ASSERT_TRUE(std::regex_match(
      lines[0], m,
      std::regex(R"(halfcar run: sweep: 3/10 evaluations, 1 failed, best 2\.5, ETA (\d+) s)")))
      << lines[0];
  EXPECT_GE(std::stol(m[1]), 3);
  EXPECT_TRUE(std::regex_match(
      lines[1], std::regex(R"(halfcar run: sweep: done, 10 evaluations, 2 failed, \d+\.\d s)")))
      << lines[1];

  // No total: no ETA, the elapsed seconds instead; no best: no best field.
  ::testing::internal::CaptureStderr();
  unknown_total.Update(7, 0);
  EXPECT_TRUE(std::regex_match(
      ::testing::internal::GetCapturedStderr(),
      std::regex("halfcar run: optimize: 7 evaluations, 0 failed, \\d+ s\n")));

  ::testing::internal::CaptureStderr();
  infeasible.Update(5, 0, 0.125, false);
  const std::string infeasible_line = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(infeasible_line.find(", best 0.125 (infeasible), "), std::string::npos)
      << infeasible_line;

  ::testing::internal::CaptureStderr();
  disabled.Update(3, 0, 1.0);
  disabled.Finish(10, 0);
  never_updated.Finish(10, 0);  // nothing printed before: no final line either
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");

  EXPECT_GE(with_total.Elapsed(), 1.1);
}

}  // namespace
}  // namespace halfcar
