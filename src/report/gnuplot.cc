#include "report/gnuplot.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace halfcar {

namespace fs = std::filesystem;

bool GnuplotAvailable() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  const std::string dirs(path);
  size_t begin = 0;
  while (begin <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', begin), dirs.size());
    // An empty entry is the current directory, as for the shell.
    const std::string dir = end > begin ? dirs.substr(begin, end - begin) : ".";
    const std::string candidate = dir + "/gnuplot";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return true;
    begin = end + 1;
  }
  return false;
}

const char* GnuplotPngTerminalLine() {
  return "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) "
         "{ set terminal pngcairo size 900,650 font ',11' } else { set terminal png size 900,650 }";
}

const char* GnuplotTerminalLine(FigureFormat format) {
  switch (format) {
    case FigureFormat::kSvg:
      // A white background like the PNG figures', not the viewer's (dark themes hide the axes).
      return "set terminal svg size 900,650 font ',11' background rgb 'white'";
    case FigureFormat::kPng: break;
  }
  return GnuplotPngTerminalLine();
}

const char* FileExtension(FigureFormat format) {
  return format == FigureFormat::kSvg ? "svg" : "png";
}

std::optional<FigureFormat> FigureFormatFromName(const std::string& name) {
  if (name == "png") return FigureFormat::kPng;
  if (name == "svg") return FigureFormat::kSvg;
  return std::nullopt;
}

void RemoveOtherFormat(const std::string& file, FigureFormat format) {
  const FigureFormat other = format == FigureFormat::kSvg ? FigureFormat::kPng : FigureFormat::kSvg;
  std::error_code ec;
  fs::remove(fs::path(file).replace_extension(FileExtension(other)), ec);
}

std::string GnuplotQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

PlotOutcome RunGnuplot(const std::string& script_file, const std::string& working_dir,
                       const std::string& partial_file, const std::string& file) {
  if (!GnuplotAvailable()) return {false, "gnuplot not found on PATH; no plot " + file};
  const std::string command = "cd " + ShellQuote(working_dir.empty() ? "." : working_dir) +
                              " && gnuplot " + ShellQuote(script_file) + " 2>/dev/null";
  const int status = std::system(command.c_str());
  std::error_code ec;
  if (status != 0 || !fs::exists(partial_file)) {
    fs::remove(partial_file, ec);
    return {false, "gnuplot failed (status " + std::to_string(status) + "); no plot " + file};
  }
  fs::rename(partial_file, file, ec);
  if (ec) {
    fs::remove(partial_file, ec);
    return {false, "cannot move plot into place: " + file};
  }
  return {true, ""};
}

}  // namespace halfcar
