// `halfcar report DIR`, `run --no-report`, the fit's report and what a missing charting
// library does: exit 4 with one line before any file, never a broken report.
#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "cli/cli_runner.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;
using testing::RunHalfcar;

const fs::path kSource = HALFCAR_SOURCE_DIR;

fs::path CopyOf(const std::string& study, const std::string& name) {
  const fs::path dir = testing::FreshDir(name);
  for (const auto& e : fs::directory_iterator(kSource / "results" / study)) {
    if (e.path().filename() != "report.html") fs::copy_file(e.path(), dir / e.path().filename());
  }
  return dir;
}
size_t Lines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

struct NoLibrary {
  explicit NoLibrary(const std::string& name) : dir(testing::FreshDir(name)) {
    ::setenv("HALFCAR_REPORT_LIBRARY_DIR", dir.c_str(), 1);
  }
  ~NoLibrary() { ::unsetenv("HALFCAR_REPORT_LIBRARY_DIR"); }
  fs::path dir;
};

TEST(ReportCommand, RebuildsTheReportFromTheFolderAlone) {
  const fs::path dir = CopyOf("comfort_vs_road_holding", "cli_report");
  const auto r = RunHalfcar("report " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "halfcar report: " + (dir / "report.html").string() + "\n");
  EXPECT_GT(fs::file_size(dir / "report.html"), 100000u);
}

TEST(ReportCommand, AFolderNoStudyWroteIsBadInputInOneLine) {
  const fs::path dir = testing::FreshDir("cli_report_empty");
  const auto r = RunHalfcar("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "halfcar report: error: " + (dir / "summary.json").string() +
                       ": cannot open file (missing: not the output folder of a finished study)\n");
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_EQ(RunHalfcar("report").exit_code, 2);
}

TEST(ReportCommand, WithoutTheChartingLibraryEveryCommandStopsBeforeAnyFile) {
  const fs::path out = testing::FreshDir("cli_no_library_out");
  const std::string study = (kSource / "studies" / "comfort_vs_road_holding.json").string();
  {
    const NoLibrary missing("cli_no_library");
    const auto run = RunHalfcar("run " + study + " --quiet -o " + (out / "run").string());
    EXPECT_EQ(run.exit_code, 4) << run.err;
    EXPECT_EQ(run.err.rfind("halfcar run: installation error: the report's charting library (Vega-Lite) is not "
                            "installed: " + (missing.dir / "versions.json").string() + " is missing",
                            0),
              0u)
        << run.err;
    EXPECT_EQ(Lines(run.err), 1u) << run.err;
    EXPECT_FALSE(fs::exists(out / "run" / "evaluations.sqlite"));

    const fs::path copy = CopyOf("comfort_vs_road_holding", "cli_no_library_report");
    const auto report = RunHalfcar("report " + copy.string());
    EXPECT_EQ(report.exit_code, 4);
    EXPECT_EQ(Lines(report.err), 1u) << report.err;
    EXPECT_FALSE(fs::exists(copy / "report.html"));

    const std::string fit = (kSource / "studies" / "fit_example.json").string();
    const auto fitted = RunHalfcar("fit " + fit + " -o " + (out / "fit" / "fit.json").string() + " --no-plots");
    EXPECT_EQ(fitted.exit_code, 4) << fitted.err;
    EXPECT_FALSE(fs::exists(out / "fit" / "fit.json"));

    // --no-report needs no library.
    const auto plain = RunHalfcar("run " + study + " --quiet --no-plots --no-report -o " + (out / "plain").string());
    EXPECT_EQ(plain.exit_code, 0) << plain.err;
    EXPECT_TRUE(fs::exists(out / "plain" / "summary.json"));
    EXPECT_FALSE(fs::exists(out / "plain" / "report.html"));
  }
  const auto with = RunHalfcar("run " + study + " --quiet --no-plots -o " + (out / "plain").string());
  EXPECT_EQ(with.exit_code, 0) << with.err;
  EXPECT_TRUE(fs::exists(out / "plain" / "report.html"));
}

TEST(ReportCommand, TheFitWritesItsReportBesideItsResult) {
  const fs::path out = testing::FreshDir("cli_fit_report");
  const std::string fit = (kSource / "studies" / "fit_example.json").string();
  const auto r = RunHalfcar("fit " + fit + " -o " + (out / "fit.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "report.html"));
  const std::string html = testing::ReadWholeFile((out / "report.html").string());
  EXPECT_NE(html.find("Bouc–Wen fit"), std::string::npos);
  EXPECT_NE(html.find("N s/m"), std::string::npos);
  EXPECT_EQ(std::count(html.begin(), html.end(), '\0'), 0);
  const auto none = RunHalfcar("fit " + fit + " -o " + (out / "b" / "fit.json").string() + " --no-report --no-plots");
  EXPECT_EQ(none.exit_code, 0) << none.err;
  EXPECT_FALSE(fs::exists(out / "b" / "report.html"));
}

}  // namespace
}  // namespace halfcar
