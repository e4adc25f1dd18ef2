// Where the charting library is found, what a missing file says, and what is inlined.
#include "report/chart_library.h"

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "base/errors.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("chart_library_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteLibrary(const fs::path& dir) {
  for (const char* name : {"vega", "vega-lite", "vega-embed"}) {
    std::ofstream(dir / (std::string(name) + ".min.js"))
        << "var " << (name[4] == '\0' ? "vega" : "x") << " = '</script>';\n//# sourceMappingURL=" << name
        << ".min.js.map" << (name[4] == '\0' ? "" : "\n");  // npm's builds end with a newline
    std::ofstream(dir / (std::string(name) + ".LICENSE")) << "BSD-3-Clause " << name;
  }
  std::ofstream(dir / "versions.json") << R"({"vega": "5.33.0", "vega-lite": "5.23.0", "vega-embed": "6.29.0"})";
}

struct LibraryDir {
  explicit LibraryDir(const fs::path& dir) { ::setenv("HALFCAR_REPORT_LIBRARY_DIR", dir.c_str(), 1); }
  ~LibraryDir() { ::unsetenv("HALFCAR_REPORT_LIBRARY_DIR"); }
};

TEST(ChartLibrary, TheBuildTreeHasItWhereTheProgramLooks) {
  const ChartLibrary library = LoadChartLibrary();
  ASSERT_EQ(library.scripts.size(), 3u);
  EXPECT_EQ(library.scripts[0].name, "vega");
  EXPECT_EQ(library.scripts[1].name, "vega-lite");
  EXPECT_EQ(library.scripts[2].name, "vega-embed");
  // The versions package-lock.json pins.
  EXPECT_EQ(library.scripts[0].version, "5.33.0");
  EXPECT_EQ(library.scripts[1].version, "5.23.0");
  EXPECT_EQ(library.scripts[2].version, "6.29.0");
  for (const auto& s : library.scripts) {
    EXPECT_GT(s.text.size(), 10000u) << s.name;
    EXPECT_EQ(s.text.find("sourceMappingURL"), std::string::npos) << s.name;
    EXPECT_NE(s.license.find("Copyright"), std::string::npos) << s.name;
  }
}

TEST(ChartLibrary, AMissingFileIsAnInstallationErrorNamingIt) {
  const fs::path dir = Scratch("missing");
  WriteLibrary(dir);
  fs::remove(dir / "vega-lite.min.js");
  const LibraryDir env(dir);
  EXPECT_EQ(ChartLibraryCandidates(), std::vector<fs::path>{dir});
  try {
    RequireChartLibrary();
    FAIL() << "no error";
  } catch (const InstallationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "vega-lite.min.js").string() + " is missing"), std::string::npos) << what;
    EXPECT_NE(what.find("--no-report"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_THROW(LoadChartLibrary(), InstallationError);
}

TEST(ChartLibrary, ScriptsAreInlinedWithoutTheirSourceMapAndCannotCloseTheirElement) {
  const fs::path dir = Scratch("complete");
  WriteLibrary(dir);
  const LibraryDir env(dir);
  const ChartLibrary library = LoadChartLibrary();
  EXPECT_EQ(library.directory, dir);
  ASSERT_EQ(library.scripts.size(), 3u);
  EXPECT_EQ(library.scripts[0].text, "var vega = '<\\/script>';\n");
  EXPECT_EQ(library.scripts[1].text, "var x = '<\\/script>';\n");
  EXPECT_EQ(library.scripts[2].license, "BSD-3-Clause vega-embed");
  std::ofstream(dir / "versions.json") << "{\"vega\": 5}";
  EXPECT_THROW(LoadChartLibrary(), InstallationError);
}

}  // namespace
}  // namespace halfcar
