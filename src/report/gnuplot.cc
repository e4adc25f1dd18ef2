#include "report/gnuplot.h"

#include <cstdlib>
#include <filesystem>

namespace halfcar {

namespace fs = std::filesystem;

bool GnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

const char* GnuplotPngTerminal() {
  static const bool cairo =
      std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;
  return cairo ? "pngcairo size 900,650 font ',11'" : "png size 900,650";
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
                       const std::string& partial_png, const std::string& png) {
  if (!GnuplotAvailable()) return {false, "gnuplot not found on PATH; no plot " + png};
  const std::string command = "cd " + ShellQuote(working_dir.empty() ? "." : working_dir) +
                              " && gnuplot " + ShellQuote(script_file) + " 2>/dev/null";
  const int status = std::system(command.c_str());
  std::error_code ec;
  if (status != 0 || !fs::exists(partial_png)) {
    fs::remove(partial_png, ec);
    return {false, "gnuplot failed (status " + std::to_string(status) + "); no plot " + png};
  }
  fs::rename(partial_png, png, ec);
  if (ec) {
    fs::remove(partial_png, ec);
    return {false, "cannot move plot into place: " + png};
  }
  return {true, ""};
}

}  // namespace halfcar
