// A study's folder read back: every row counted, a sample beyond the table's budget that
// keeps the failed and the marked rows, and the errors of folders that are none.
#include "study/study_folder.h"

#include <algorithm>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
const fs::path kResults = fs::path(HALFCAR_SOURCE_DIR) / "results";

fs::path CopyOf(const std::string& study, const std::string& name) {
  const fs::path dir = testing::FreshDir(name);
  for (const auto& e : fs::directory_iterator(kResults / study)) fs::copy_file(e.path(), dir / e.path().filename());
  return dir;
}

TEST(StudyFolder, EveryShippedFolderReadsWholeWithItsRowsAndTables) {
  for (const char* study : {"seed_paper", "comfort_vs_road_holding", "iso_comfort_vs_road_holding",
                            "preview_per_speed", "driver_comfort_iso_weighted"}) {
    const StudyFolder f = ReadStudyFolder(kResults / study);
    const testing::CsvRows csv = testing::ReadCsv(kResults / study / "evaluations.csv");
    EXPECT_EQ(f.evaluations, static_cast<long>(csv.size() - 1)) << study;
    EXPECT_FALSE(f.sampled) << study;
    ASSERT_EQ(f.table_rows.size(), csv.size() - 1) << study;
    EXPECT_EQ(f.header, csv[0]) << study;
    EXPECT_EQ(f.table_rows.back(), csv.back()) << study;
    EXPECT_EQ(f.kind, f.summary["kind"]) << study;
    EXPECT_FALSE(f.tables.count("evaluations")) << study;
  }
  const StudyFolder paper = ReadStudyFolder(kResults / "seed_paper");
  EXPECT_TRUE(paper.Table("fig10_front_wheel_travel_mc"));
  EXPECT_FALSE(paper.Table("fig10_front_wheel_travel_mc_2se"));  // the same numbers doubled
  EXPECT_EQ(paper.variable_paths, (std::vector<std::string>{"/road/speed", "/control/preview_distance"}));
  const StudyFolder pareto = ReadStudyFolder(kResults / "comfort_vs_road_holding");
  // The front's designs and the knee are found among the rows, by their variables' text.
  EXPECT_EQ(pareto.marked.size(), pareto.Table("pareto")->rows.size());
  EXPECT_EQ(pareto.cloud.size(), static_cast<size_t>(pareto.evaluations - pareto.failed));
  const StudyFolder each = ReadStudyFolder(kResults / "preview_per_speed");
  EXPECT_EQ(each.fixed_paths, std::vector<std::string>{"/road/speed"});
  EXPECT_EQ(each.marked.size(), each.summary["runs"].size());
}

TEST(StudyFolder, BeyondItsBudgetTheTableKeepsFailedAndMarkedRowsAndAnEvenSample) {
  const fs::path dir = CopyOf("iso_comfort_vs_road_holding", "ten_thousand");
  const testing::CsvRows csv = testing::ReadCsv(dir / "evaluations.csv");
  const size_t status = std::find(csv[0].begin(), csv[0].end(), "status") - csv[0].begin();
  std::ofstream out(dir / "evaluations.csv");
  for (size_t i = 0; i < csv[0].size(); ++i) out << (i ? "," : "") << csv[0][i];
  out << "\n";
  long failed = 0;
  for (long r = 0; r < 10000; ++r) {
    std::vector<std::string> row = csv[1 + static_cast<size_t>(r) % (csv.size() - 1)];
    row[0] = std::to_string(r);
    if (r % 97 == 5) {
      row[status] = "failed";
      row[status + 1] = "\"no stabilizing solution, residual 1e+3\"";
      ++failed;
    }
    for (size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
    out << "\n";
  }
  out.close();
  const StudyFolder f = ReadStudyFolder(dir);
  EXPECT_EQ(f.evaluations, 10000);
  EXPECT_EQ(f.failed, failed);
  EXPECT_TRUE(f.sampled);
  EXPECT_LT(f.table_rows.size(), 10000u);
  EXPECT_GT(f.table_rows.size(), 1000u);
  size_t bytes = 0, failed_rows = 0;
  std::set<std::string> keys;
  for (const auto& row : f.table_rows) {
    for (const auto& field : row) bytes += field.size() + 1;
    if (row[status] == "failed") {
      ++failed_rows;
      EXPECT_EQ(row[status + 1], "no stabilizing solution, residual 1e+3");
    }
    keys.insert(DesignKey({row[1], row[2], row[3], row[4]}));
  }
  EXPECT_LE(bytes, kReportTableBytes * 11 / 10);
  EXPECT_EQ(failed_rows, static_cast<size_t>(failed));
  for (const auto& [key, row] : f.marked) EXPECT_TRUE(keys.count(key)) << key;
  // In file order.
  for (size_t i = 1; i < f.table_rows.size(); ++i) {
    EXPECT_LT(std::stol(f.table_rows[i - 1][0]), std::stol(f.table_rows[i][0]));
  }
}

TEST(StudyFolder, AFolderThatNoStudyWroteIsAnInputErrorNamingTheFile) {
  const fs::path dir = testing::FreshDir("not_a_study");
  try {
    ReadStudyFolder(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "summary.json").string() + ": cannot open file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadStudyFolder(dir / "missing"), InputError);
  std::ofstream(dir / "summary.json") << R"({"kind": "sweep", "name": "x"})";
  EXPECT_THROW(ReadStudyFolder(dir), InputError);  // no evaluations.csv
  std::ofstream(dir / "evaluations.csv") << "evaluation,/a,status,reason\n0,1,ok,\n1,2,ok\n";
  try {
    ReadStudyFolder(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("evaluations.csv:3: 3 fields (expected 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace halfcar
