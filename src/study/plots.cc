#include "study/plots.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace halfcar::study {

namespace {

namespace fs = std::filesystem;

bool GnuplotAvailable() {
  static const bool available = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  return available;
}

// pngcairo draws anti-aliased lines; the libgd png terminal is the fallback.
const char* PngTerminal() {
  static const bool cairo =
      std::system("gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;
  return cairo ? "pngcairo size 900,650 font ',11'" : "png size 900,650";
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string GnuplotScript(const PlotSpec& plot, const std::string& png_file) {
  std::string s;
  s += "set terminal " + std::string(PngTerminal()) + "\n";
  s += "set output " + Quote(png_file) + "\n";
  s += "set datafile separator ','\n";
  s += "set datafile missing 'NaN'\n";
  s += "set title " + Quote(plot.title) + " noenhanced\n";
  s += "set xlabel " + Quote(plot.x_label) + " noenhanced\n";
  s += "set ylabel " + Quote(plot.y_label) + " noenhanced\n";
  s += "set grid\nset key " + plot.key + " noenhanced\n";
  if (plot.log_x) s += "set logscale x\n";
  if (plot.log_y) s += "set logscale y\n";
  s += plot.settings;
  if (!plot.settings.empty() && plot.settings.back() != '\n') s += "\n";
  s += "plot ";
  for (size_t i = 0; i < plot.curves.size(); ++i) {
    const PlotCurve& c = plot.curves[i];
    if (i) s += ", \\\n     ";
    // Data files are referenced by name relative to the script's directory.
    s += Quote(fs::path(c.data_file).filename().string()) + " skip 1 using " +
         std::to_string(c.x_column) + ":" + std::to_string(c.y_column) +
         (c.error_column > 0 ? ":" + std::to_string(c.error_column) : std::string()) + " with " + c.style +
         " title " + Quote(c.title);
  }
  s += "\n";
  return s;
}

PlotOutcome WritePlot(const PlotSpec& plot, const std::string& png_file) {
  const fs::path png(png_file);
  const fs::path dir = png.parent_path().empty() ? fs::path(".") : png.parent_path();
  const fs::path script = fs::path(png_file).replace_extension(".gp");
  {
    std::ofstream out(script);
    out << GnuplotScript(plot, png.filename().string());
    if (!out) return {false, "cannot write " + script.string()};
  }
  if (!GnuplotAvailable()) return {false, "gnuplot not found on PATH; no plot " + png_file};
  // Draw into a temporary name and rename, so no partial image remains.
  const fs::path partial = dir / (png.stem().string() + ".partial.png");
  std::string text = GnuplotScript(plot, partial.filename().string());
  const fs::path partial_script = dir / (png.stem().string() + ".partial.gp");
  {
    std::ofstream out(partial_script);
    out << text;
  }
  const std::string command =
      "cd " + ShellQuote(dir.string()) + " && gnuplot " +
      ShellQuote(partial_script.filename().string()) +
      " 2>/dev/null";
  const int status = std::system(command.c_str());
  std::error_code ec;
  fs::remove(partial_script, ec);
  if (status != 0 || !fs::exists(partial)) {
    fs::remove(partial, ec);
    return {false, "gnuplot failed (status " + std::to_string(status) + "); no plot " + png_file};
  }
  fs::rename(partial, png, ec);
  if (ec) {
    fs::remove(partial, ec);
    return {false, "cannot move plot into place: " + png_file};
  }
  return {true, ""};
}

}  // namespace halfcar::study
