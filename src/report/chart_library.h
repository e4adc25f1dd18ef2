#pragma once
// The charting library the HTML reports inline: Vega-Lite (with Vega, which renders its
// compiled specs, and vega-embed, which puts a spec into a page with HTML tooltips), from the
// npm packages package-lock.json pins. The build copies their minified scripts, licenses and
// versions into <build>/share/halfcar/report; `cmake --install` puts them into
// <prefix>/share/halfcar/report (and next to the Python extension, under report/).
#include <filesystem>
#include <string>
#include <vector>

namespace halfcar {

struct ChartLibrary {
  std::filesystem::path directory;  // where it was found
  struct Script {
    std::string name;     // "vega", "vega-lite", "vega-embed"
    std::string version;  // "5.33.0"
    std::string text;     // the minified script, its source-map comment removed
    std::string license;  // the package's LICENSE text
  };
  std::vector<Script> scripts;  // in the order the page loads them
};

// Where the library's directory is looked for, in order: $HALFCAR_REPORT_LIBRARY_DIR alone
// when that is set; otherwise the build tree's share/halfcar/report when the calling
// executable or extension lives in the build tree; the directory of the installation a
// program was built against (beside halfcar_installed_plugin_dir()); the calling object's own
// report/ (the installed Python package), the install tree's relative to it (bin/ to
// share/halfcar/report), and the configured install prefix's.
std::vector<std::filesystem::path> ChartLibraryCandidates();

// The library from the first candidate that holds all of its files. Throws InstallationError
// (one line naming the file and where it was looked for) when none does.
ChartLibrary LoadChartLibrary();

// Throws the same InstallationError without reading the scripts: a study checks it before it
// writes any file.
void RequireChartLibrary();

}  // namespace halfcar
