#include "report/chart_library.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "base/plugin_loader.h"

namespace halfcar {

namespace {

namespace fs = std::filesystem;

// The files of each package in the library's directory (the build copies them so).
struct PackageFiles {
  const char* name;
  const char* script;
  const char* license;
};
constexpr PackageFiles kPackages[] = {
    {"vega", "vega.min.js", "vega.LICENSE"},
    {"vega-lite", "vega-lite.min.js", "vega-lite.LICENSE"},
    {"vega-embed", "vega-embed.min.js", "vega-embed.LICENSE"},
};
constexpr const char* kVersions = "versions.json";

std::vector<fs::path> RequiredFiles(const fs::path& dir) {
  std::vector<fs::path> files{dir / kVersions};
  for (const PackageFiles& p : kPackages) {
    files.push_back(dir / p.script);
    files.push_back(dir / p.license);
  }
  return files;
}

// The first file of the candidate that is missing, or empty when it has them all.
fs::path FirstMissing(const fs::path& dir) {
  for (const fs::path& file : RequiredFiles(dir)) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return file;
  }
  return {};
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) {
    throw InstallationError("the report's charting library file " + file.string() +
                            " cannot be read; reinstall halfcar");
  }
  return text;
}

// The script as a page can inline it: without the comment naming its source map (a browser
// with its developer tools open would ask for that file beside the report), and with no
// "</script" that would end its element ("<\/" means the same inside a JavaScript string).
std::string Inlinable(std::string text) {
  // The comment is the file's last line (npm's builds end it with a newline).
  const size_t at = text.rfind("//# sourceMappingURL=");
  if (at != std::string::npos) {
    const size_t end = text.find('\n', at);
    if (end == std::string::npos || text.find_first_not_of(" \t\r\n", end) == std::string::npos) {
      text.erase(at);
    }
  }
  for (size_t i = 0; (i = text.find("</", i)) != std::string::npos; i += 2) {
    static const char kTag[] = "script";
    bool match = i + 8 <= text.size();
    for (size_t k = 0; match && k < 6; ++k) {
      match = std::tolower(static_cast<unsigned char>(text[i + 2 + k])) == kTag[k];
    }
    if (match) text.replace(i, 2, "<\\/");
  }
  return text;
}

// The directory in which the first complete candidate was found; throws InstallationError.
fs::path FindLibrary() {
  std::ostringstream tried;
  fs::path first_missing;
  for (const fs::path& dir : ChartLibraryCandidates()) {
    const fs::path missing = FirstMissing(dir);
    if (missing.empty()) return dir;
    if (first_missing.empty()) first_missing = missing;
    tried << (tried.tellp() > 0 ? ", " : "") << dir.string();
  }
  throw InstallationError(
      "the report's charting library (Vega-Lite) is not installed: " + first_missing.string() +
      " is missing (looked in " + tried.str() +
      "); run scripts/setup.sh and rebuild, set HALFCAR_REPORT_LIBRARY_DIR to its directory, "
      "or leave the report out (halfcar run --no-report, run_study(report=False) in Python)");
}

}  // namespace

std::vector<fs::path> ChartLibraryCandidates() {
  if (const char* dir = std::getenv("HALFCAR_REPORT_LIBRARY_DIR"); dir != nullptr && *dir != '\0') {
    return {fs::path(dir)};
  }
  const fs::path self = LinkedObjectPath();
  std::vector<fs::path> candidates;
  const std::string build = HALFCAR_BUILD_DIR "/";
  if (!self.empty() && self.string().compare(0, build.size(), build) == 0) {
    candidates.emplace_back(HALFCAR_BUILD_REPORT_LIBRARY_DIR);
  }
  if (halfcar_installed_plugin_dir != nullptr) {
    if (const char* dir = halfcar_installed_plugin_dir(); dir != nullptr && *dir != '\0') {
      candidates.push_back((fs::path(dir) / HALFCAR_PLUGIN_TO_REPORT_LIBRARY_DIR).lexically_normal());
    }
  }
  if (!self.empty()) {
    const fs::path here = self.parent_path();
    candidates.push_back(here / "report");
    candidates.push_back((here / HALFCAR_RELATIVE_REPORT_LIBRARY_DIR).lexically_normal());
  }
  candidates.emplace_back(HALFCAR_INSTALL_REPORT_LIBRARY_DIR);
  return candidates;
}

void RequireChartLibrary() { FindLibrary(); }

ChartLibrary LoadChartLibrary() {
  ChartLibrary library;
  library.directory = FindLibrary();
  nlohmann::json versions;
  try {
    versions = nlohmann::json::parse(ReadText(library.directory / kVersions));
  } catch (const nlohmann::json::exception&) {
    throw InstallationError("the report's charting library file " +
                            (library.directory / kVersions).string() +
                            " is not valid JSON; reinstall halfcar");
  }
  for (const PackageFiles& p : kPackages) {
    ChartLibrary::Script script;
    script.name = p.name;
    const auto v = versions.find(p.name);
    if (v == versions.end() || !v->is_string()) {
      throw InstallationError("the report's charting library file " +
                              (library.directory / kVersions).string() + " names no version of " +
                              p.name + "; reinstall halfcar");
    }
    script.version = v->get<std::string>();
    script.text = Inlinable(ReadText(library.directory / p.script));
    script.license = ReadText(library.directory / p.license);
    library.scripts.push_back(std::move(script));
  }
  return library;
}

}  // namespace halfcar
