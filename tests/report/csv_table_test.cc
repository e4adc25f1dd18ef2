#include "report/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(FormatNumber, ShortestTextThatReadsBackExactly) {
  for (double v : {0.1, 1.0 / 3.0, 4.2210e-3, -1e-300, 6.02214076e23, 1290.0, 0.0}) {
    const std::string s = FormatNumber(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1290.0), "1290");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "NaN");
}

TEST(CsvTable, QuotesFieldsThatNeedIt) {
  CsvTable t;
  t.header = {"/rms/front/tyre_deflection", "reason"};
  t.AddRow({"0.004", "closed loop unstable, max Re = 0.1"});
  t.AddRow({"1", "said \"no\"\nthen stopped"});
  EXPECT_EQ(t.ToText(),
            "/rms/front/tyre_deflection,reason\n"
            "0.004,\"closed loop unstable, max Re = 0.1\"\n"
            "1,\"said \"\"no\"\" then stopped\"\n");
}

}  // namespace
}  // namespace halfcar
