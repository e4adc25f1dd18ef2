#include "report/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "support/study_builders.h"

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

// Row by row, the same bytes as the table's text.
TEST(CsvWriter, WritesWhatToTextWould) {
  const std::filesystem::path dir = testing::FreshDir("csv_writer");
  CsvTable t;
  t.header = {"a", "b,c", "d"};
  t.AddRow({"1", "say \"hi\"", "x\ny"});
  t.AddRow({FormatNumber(0.1), FormatNumber(std::nan("")), ""});
  CsvWriter writer((dir / "t.csv").string(), t.header);
  for (const auto& row : t.rows) writer.WriteRow(row);
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
  writer.Commit();
  std::ifstream in(dir / "t.csv", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), t.ToText());
}

TEST(ParseCsv, ReadsBackWhatToTextWrites) {
  CsvTable t;
  t.header = {"evaluation", "/vehicle/front/damping", "reason"};
  t.AddRow({"0", FormatNumber(1.0 / 3.0), ""});
  t.AddRow({"1", "NaN", "closed loop unstable, max Re = 0.1"});
  t.AddRow({"2", "1290", "said \"no\""});
  const CsvTable back = ParseCsv(t.ToText(), "t.csv");
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(back.rows, t.rows);
  EXPECT_EQ(std::strtod(back.rows[0][1].c_str(), nullptr), 1.0 / 3.0);
  // CRLF line ends and a last line without one.
  const CsvTable crlf = ParseCsv("a,b\r\n1,2\r\n3,\"x,\r\ny\"", "t.csv");
  ASSERT_EQ(crlf.rows.size(), 2u);
  EXPECT_EQ(crlf.rows[1][1], "x,\r\ny");
}

// The view holds the same fields, as views of the text or of its unquoted copies; it stays
// valid when moved.
TEST(ParseCsvView, SplitsInPlace) {
  const std::string text = "a,b,c\n1,\"x \"\"y\"\"\",\n2,short,\"\"\n3,,z";
  CsvView view;
  view = ParseCsvView(text, "t.csv");
  ASSERT_EQ(view.header.size(), 3u);
  ASSERT_EQ(view.rows, 3u);
  EXPECT_EQ(view.at(0, 1), "x \"y\"");
  EXPECT_EQ(view.at(0, 2), "");
  EXPECT_EQ(view.at(1, 1), "short");
  EXPECT_EQ(view.at(1, 2), "");
  EXPECT_EQ(view.at(2, 1), "");
  EXPECT_EQ(view.at(2, 2), "z");
  EXPECT_EQ(view.at(1, 1).data(), text.data() + text.find("short"));
  const CsvTable table = ParseCsv(text, "t.csv");
  for (size_t r = 0; r < view.rows; ++r) {
    for (size_t c = 0; c < 3; ++c) EXPECT_EQ(table.rows[r][c], view.at(r, c));
  }
  // A last line that ends in a separator has an empty last field.
  EXPECT_EQ(ParseCsvView("a,b\n1,", "t.csv").at(0, 1), "");
  EXPECT_EQ(ParseCsvView("", "t.csv").rows, 0u);
}

TEST(ParseCsv, NamesTheLineOfAMalformedRow) {
  try {
    ParseCsv("a,b\n1,2\n3\n", "t.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.csv:3: 1 fields where the header has 2");
  }
  EXPECT_THROW(ParseCsv("a,b\n1,\"2\n", "t.csv"), InputError);
  EXPECT_THROW(ReadCsv("/nonexistent/halfcar.csv"), InputError);
}

}  // namespace
}  // namespace halfcar
