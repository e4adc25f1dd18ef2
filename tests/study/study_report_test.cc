// report.html of a study's folder: its table holds evaluations.csv's numbers, its sections
// what the study did, the chosen design against the base design in percent; 10,000
// evaluations stay within 5 MB; a missing charting library writes nothing.
#include "study/study_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const fs::path kResults = fs::path(HALFCAR_SOURCE_DIR) / "results";

fs::path CopyOf(const std::string& study, const std::string& name) {
  const fs::path dir = testing::FreshDir(name);
  for (const auto& e : fs::directory_iterator(kResults / study)) {
    if (e.path().filename() != "report.html") fs::copy_file(e.path(), dir / e.path().filename());
  }
  return dir;
}
std::string Read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"halfcar-data\">";
  const size_t from = html.find(open) + open.size();
  return json::parse(html.substr(from, html.find("</script>", from) - from));
}

TEST(StudyReport, TheTableHoldsEveryCellOfEvaluationsCsv) {
  for (const char* study : {"seed_paper", "comfort_vs_road_holding", "preview_per_speed"}) {
    const fs::path dir = CopyOf(study, std::string("report_") + study);
    const fs::path file = WriteStudyReport(dir);
    EXPECT_EQ(file, dir / "report.html");
    const std::string html = Read(file);
    const json data = PageData(html);
    const testing::CsvRows csv = testing::ReadCsv(dir / "evaluations.csv");
    const json& rows = data["table"]["rows"];
    ASSERT_EQ(rows.size(), csv.size() - 1) << study;
    EXPECT_EQ(data["table"]["total"], csv.size() - 1);
    for (size_t c = 0; c < csv[0].size(); ++c) EXPECT_EQ(data["table"]["columns"][c]["name"], csv[0][c]);
    size_t compared = 0;
    for (size_t r = 0; r < rows.size(); ++r) {
      for (size_t c = 0; c < csv[0].size(); ++c) {
        const std::string& want = csv[r + 1][c];
        const json& got = rows[r][c];
        if (got.is_number()) {
          EXPECT_EQ(got.get<double>(), std::strtod(want.c_str(), nullptr)) << study << " " << r << " " << c;
        } else if (got.is_null()) {
          EXPECT_EQ(want, "NaN");
        } else {
          EXPECT_EQ(got.get<std::string>(), want);
        }
        ++compared;
      }
    }
    EXPECT_EQ(compared, (csv.size() - 1) * csv[0].size());
    for (const char* id : {"id=\"study\"", "id=\"best\"", "id=\"evaluations\"", "id=\"warnings\"", "id=\"provenance\""}) {
      EXPECT_NE(html.find(id), std::string::npos) << study << " " << id;
    }
    EXPECT_LE(html.size(), 5'000'000u) << study;
  }
}

TEST(StudyReport, TheKneeIsComparedWithTheBaseDesignInPercent) {
  const fs::path dir = CopyOf("comfort_vs_road_holding", "report_knee");
  const std::string html = Read(WriteStudyReport(dir));
  const json summary = json::parse(Read(dir / "summary.json"));
  ASSERT_TRUE(summary.contains("base")) << "results/ are regenerated with the base design";
  const json& base = summary["base"]["designs"][0];
  const json& knee = summary["pareto"]["knee"];
  for (const std::string m : {"/rms/body/heave_acceleration", "/rms/front/tyre_deflection"}) {
    const double b = base["metrics"][m], k = knee["metrics"][m];
    char percent[32];
    std::snprintf(percent, sizeof percent, "%+.2f %%", 100 * (k - b) / std::abs(b));
    EXPECT_NE(html.find(percent), std::string::npos) << m << " " << percent;
  }
  EXPECT_NE(html.find("Knee of the Pareto front"), std::string::npos);
  EXPECT_NE(html.find("rms heave acceleration at the centre of gravity [m/s²]"), std::string::npos);
}

TEST(StudyReport, TenThousandEvaluationsStayWithinFiveMegabytesAndSaySo) {
  const fs::path dir = CopyOf("iso_comfort_vs_road_holding", "report_big");
  const testing::CsvRows csv = testing::ReadCsv(dir / "evaluations.csv");
  std::ofstream out(dir / "evaluations.csv");
  for (size_t i = 0; i < csv[0].size(); ++i) out << (i ? "," : "") << csv[0][i];
  out << "\n";
  for (long r = 0; r < 10000; ++r) {
    std::vector<std::string> row = csv[1 + static_cast<size_t>(r) % (csv.size() - 1)];
    row[0] = std::to_string(r);
    for (size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
    out << "\n";
  }
  out.close();
  const fs::path file = WriteStudyReport(dir);
  EXPECT_LE(fs::file_size(file), 5'000'000u);
  const std::string html = Read(file);
  EXPECT_NE(html.find("<strong>Sampled:</strong>"), std::string::npos);
  const json data = PageData(html);
  EXPECT_TRUE(data["table"]["sampled"].get<bool>());
  EXPECT_EQ(data["table"]["total"], 10000);
  // The Pareto chart's cloud keeps every evaluation.
  EXPECT_EQ(data["charts"][0]["spec"]["layer"][0]["data"]["values"].size(), 10000u);
}

TEST(StudyReport, WithoutItsChartingLibraryNothingIsWritten) {
  const fs::path dir = CopyOf("comfort_vs_road_holding", "report_no_library");
  const fs::path empty = testing::FreshDir("no_library");
  ::setenv("HALFCAR_REPORT_LIBRARY_DIR", empty.c_str(), 1);
  EXPECT_THROW(WriteStudyReport(dir), InstallationError);
  ::unsetenv("HALFCAR_REPORT_LIBRARY_DIR");
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_FALSE(fs::exists(dir / "report.html.partial"));
}

}  // namespace
}  // namespace halfcar
