// The comparison table on hand-made documents: which measures, in which order, the places of
// every input, values an input lacks, and the changes.
#include "report/comparison.h"

#include <gtest/gtest.h>

#include "base/errors.h"

namespace halfcar {
namespace {

using nlohmann::json;

TEST(Comparison, RowsAreTheMeasuresAnyInputHasInTheTablesOrder) {
  const json a = json::parse(R"({"rms": {"front": {"suspension_stroke": 0.01, "control_force": 200},
                                         "body": {"heave_acceleration": 1.0}},
                                 "comfort": {"cg": {"total_value": 0.8}, "driver": {"total_value": 0.9}}})");
  const json b = json::parse(R"({"rms": {"front": {"suspension_stroke": 0.008, "control_force": 0}},
                                 "comfort": {"cg": {"total_value": 0.6}, "rear": {"total_value": 0.7}}})");
  const std::vector<ComparisonRow> rows = CompareMeasures({a, b});
  std::vector<std::string> pointers;
  for (const ComparisonRow& r : rows) pointers.push_back(r.pointer);
  EXPECT_EQ(pointers, (std::vector<std::string>{"/comfort/cg/total_value", "/comfort/driver/total_value",
                                                "/comfort/rear/total_value", "/rms/body/heave_acceleration",
                                                "/rms/front/suspension_stroke", "/rms/front/control_force"}));
  EXPECT_EQ(rows[1].label, "ISO 2631-1 total value at driver");
  EXPECT_EQ(rows[0].label, "ISO 2631-1 total value at the centre of gravity");
  EXPECT_EQ(rows[0].unit, "m/s²");
  EXPECT_EQ(rows[1].values[1], std::nullopt);
  EXPECT_EQ(rows[2].values[0], std::nullopt);
  const std::string md = ComparisonMarkdown({"a", "b"}, rows);
  EXPECT_NE(md.find("| ISO 2631-1 total value at the centre of gravity | m/s² | 0.8 | 0.6 (-25.0 %) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ISO 2631-1 total value at driver | m/s² | 0.9 | – |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ISO 2631-1 total value at rear | m/s² | – | 0.7 (–) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| rms front control force | N | 200 | 0 (-100.0 %) |"), std::string::npos) << md;
}

TEST(Comparison, ChangesAgainstTheFirst) {
  EXPECT_DOUBLE_EQ(*PercentChange(2.0, 3.0), 50.0);
  EXPECT_DOUBLE_EQ(*PercentChange(-2.0, -3.0), 50.0);  // relative to the first's own value
  EXPECT_EQ(PercentChange(0.0, 1.0), std::nullopt);
  EXPECT_EQ(PercentChange(std::nullopt, 1.0), std::nullopt);
  const CsvTable t = ComparisonCsv({"a", "b", "c"}, CompareMeasures({
      json::parse(R"({"rms": {"body": {"heave_acceleration": 2}}})"),
      json::parse(R"({"rms": {"body": {"heave_acceleration": 1}}})"),
      json::parse(R"({"rms": {"body": {"heave_acceleration": 4}}})")}));
  EXPECT_EQ(t.header, (std::vector<std::string>{"output", "label", "unit", "a", "b", "b change [%]", "c",
                                                "c change [%]"}));
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"/rms/body/heave_acceleration",
                                                 "rms heave acceleration at the centre of gravity",
                                                 "m/s²", "2", "1", "-50", "4", "100"}));
}

TEST(Comparison, StudyAndFitSpecsAreNoDesigns) {
  EXPECT_THROW(ComparableDocument(json::parse(R"({"study": {}})"), "", "s.json"), InputError);
  EXPECT_THROW(ComparableDocument(json::parse(R"({"loops": []})"), "", "f.json"), InputError);
  EXPECT_THROW(ComparableDocument(json::array(), "", "x.json"), InputError);
  const json result = json::parse(R"({"rms": {"body": {"heave_acceleration": 1}}})");
  EXPECT_EQ(ComparableDocument(result, "", "r.json"), result);
}

}  // namespace
}  // namespace halfcar
