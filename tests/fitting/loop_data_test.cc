#include "fitting/loop_data.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "base/errors.h"

namespace halfcar {
namespace {

// A valid loop: 2 cycles of a sine, with an extra column the reader must ignore.
std::string GoodCsv(int samples = 40) {
  std::ostringstream s;
  s.precision(17);
  s << "# rig record\ntime_s, temperature, x_m, F_N\n";
  for (int i = 0; i < samples; ++i) {
    const double t = 0.05 * i;
    const double x = 0.01 * std::sin(2 * M_PI * 2.0 * t / (0.05 * samples));
    s << t << ", 20.5, " << x << ", " << 20000 * x << "\n";
  }
  return s.str();
}

const LoopColumns kColumns{"time_s", "x_m", "F_N"};

std::string ErrorOf(const std::string& text, const LoopColumns& columns = kColumns) {
  std::istringstream in(text);
  try {
    ParseLoopCsv(in, "rig.csv", columns);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Replaces line `line` (1-based) of `text` by `replacement`.
std::string WithLine(const std::string& text, int line, const std::string& replacement) {
  std::istringstream in(text);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) out += (i == line ? replacement : l) + "\n";
  return out;
}

TEST(LoopData, ReadsNamedColumnsAndSkipsCommentsAndOthers) {
  std::istringstream in(GoodCsv());
  const LoopData loop = ParseLoopCsv(in, "rig.csv", kColumns);
  ASSERT_EQ(loop.size(), 40u);
  EXPECT_DOUBLE_EQ(loop.time[3], 0.15);
  EXPECT_NEAR(loop.force[7], 20000 * loop.displacement[7], 1e-9);
  EXPECT_EQ(loop.source, "rig.csv");
}

TEST(LoopData, MissingColumnNamesFileHeaderLineAndColumns) {
  const std::string e = ErrorOf(GoodCsv(), {"time_s", "x_m", "force"});
  EXPECT_NE(e.find("rig.csv:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("\"force\""), std::string::npos) << e;
  EXPECT_NE(e.find("\"F_N\""), std::string::npos) << e;  // lists what exists
}

TEST(LoopData, NonNumericCellNamesLineAndColumn) {
  const std::string e = ErrorOf(WithLine(GoodCsv(), 10, "0.35, 20.5, abc, 1.0"));
  EXPECT_NE(e.find("rig.csv:10:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("\"abc\""), std::string::npos) << e;
  EXPECT_NE(e.find("column \"x_m\""), std::string::npos) << e;
}

TEST(LoopData, NanAndInfinityAreRejected) {
  EXPECT_NE(ErrorOf(WithLine(GoodCsv(), 12, "0.45, 20, 0.001, nan")).find("rig.csv:12:4:"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WithLine(GoodCsv(), 12, "0.45, 20, inf, 1")).find("rig.csv:12:3:"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WithLine(GoodCsv(), 12, "0.45, 20, , 1")).find("rig.csv:12:3:"),
            std::string::npos);
}

TEST(LoopData, NonIncreasingTimeNamesLineAndColumn) {
  // Line 8 holds sample 5 (t = 0.25); repeat the time of sample 4.
  const std::string e = ErrorOf(WithLine(GoodCsv(), 8, "0.2, 20, 0.001, 20"));
  EXPECT_NE(e.find("rig.csv:8:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("strictly increasing"), std::string::npos) << e;
}

TEST(LoopData, RaggedRowIsRejected) {
  const std::string e = ErrorOf(WithLine(GoodCsv(), 9, "0.3, 20"));
  EXPECT_NE(e.find("rig.csv:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("4 cells"), std::string::npos) << e;
}

TEST(LoopData, FewerThanALoopOfSamplesIsRejected) {
  std::string e = ErrorOf(GoodCsv(12));  // two cycles but only 12 samples
  EXPECT_NE(e.find("12 samples"), std::string::npos) << e;
  EXPECT_NE(e.find("rig.csv:14:3:"), std::string::npos) << e;
  // Enough samples but displacement only rising: no closed loop.
  std::ostringstream s;
  s << "time_s,temperature,x_m,F_N\n";
  for (int i = 0; i < 50; ++i) s << i * 0.01 << ",0," << i * 1e-4 << "," << i << "\n";
  e = ErrorOf(s.str());
  EXPECT_NE(e.find("0 displacement reversals"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("").find("rig.csv:1: an empty file"), std::string::npos);
}

TEST(LoopData, ARecordingBeyondAMillionSamplesFailsAtTheFirstExtraLine) {
  // Header on line 2 (after the comment), samples from line 3: sample kMaxLoopSamples + 1 is
  // on line kMaxLoopSamples + 3, and nothing after it is read.
  const std::string text = GoodCsv(static_cast<int>(kMaxLoopSamples) + 5);
  EXPECT_EQ(ErrorOf(text), "rig.csv:" + std::to_string(kMaxLoopSamples + 3) +
                               ": more than 1000000 samples is not allowed (expected a loop of "
                               "at most that many; decimate the recording)");
}

TEST(LoopData, NonPrintableBytesAreShownEscaped) {
  const std::string message = ErrorOf("time_s,x_m,F\xff\x01\n");
  EXPECT_NE(message.find("\"F\\xff\\x01\""), std::string::npos) << message;
}

TEST(LoopData, ReversalCountIgnoresSmallNoise) {
  std::vector<double> x;
  for (int i = 0; i < 400; ++i) x.push_back(std::sin(2 * M_PI * i / 200.0) + 0.01 * ((i % 2) ? 1 : -1));
  EXPECT_EQ(CountDisplacementReversals(x), 4);  // turns at i = 50, 150, 250, 350
}

TEST(LoopData, MissingFileIsInputError) {
  EXPECT_THROW(ReadLoopCsv("/nonexistent/loop.csv", kColumns), InputError);
}

}  // namespace
}  // namespace halfcar
