#include "report/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "report/gnuplot.h"

namespace halfcar {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000"};
constexpr int kPaletteSize = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);

// Whether the CSV file (header skipped) has a row whose `x` and `y` columns (1-based) are
// finite numbers. Unreadable: true (gnuplot will say what is wrong).
bool HasFinitePoint(const fs::path& file, int x, int y) {
  std::ifstream in(file);
  if (!in) return true;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    size_t start = 0;
    while (start <= line.size()) {
      const size_t comma = std::min(line.find(',', start), line.size());
      fields.push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
    const auto finite = [&](int column) {
      if (column < 1 || static_cast<size_t>(column) > fields.size()) return false;
      char* end = nullptr;
      const std::string& f = fields[static_cast<size_t>(column - 1)];
      const double v = std::strtod(f.c_str(), &end);
      return !f.empty() && end == f.c_str() + f.size() && std::isfinite(v);
    };
    if (finite(x) && finite(y)) return true;
  }
  return false;
}

}  // namespace

const char* PlotColour(int k) { return kPalette[((k % kPaletteSize) + kPaletteSize) % kPaletteSize]; }

std::string GnuplotScript(const PlotSpec& plot, const std::string& file, FigureFormat format) {
  std::string s;
  s += std::string(GnuplotTerminalLine(format)) + "\n";
  s += "set output " + GnuplotQuote(file) + "\n";
  s += "set datafile separator ','\n";
  s += "set datafile missing 'NaN'\n";
  // The palette for curves that name no colour of their own.
  for (int k = 0; k < kPaletteSize; ++k) {
    s += "set linetype " + std::to_string(k + 1) + " lc rgb " + GnuplotQuote(kPalette[k]) + "\n";
  }
  s += "set linetype cycle " + std::to_string(kPaletteSize) + "\n";
  s += "set title " + GnuplotQuote(plot.title) + " noenhanced\n";
  s += "set xlabel " + GnuplotQuote(plot.x_label) + " noenhanced\n";
  s += "set ylabel " + GnuplotQuote(plot.y_label) + " noenhanced\n";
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
    // Appended piece by piece: GCC 12 reports a false -Wrestrict for ":" + std::string.
    s.append(GnuplotQuote(fs::path(c.data_file).filename().string())).append(" skip 1 using ");
    // A column, or the column times a factor.
    const auto scaled = [](int column, double factor) {
      if (factor == 1) return std::to_string(column);
      char text[64];
      std::snprintf(text, sizeof text, "(%.17g*column(%d))", factor, column);
      return std::string(text);
    };
    if (c.condition.empty()) {
      s.append(std::to_string(c.x_column)).append(":").append(scaled(c.y_column, c.y_scale));
    } else {
      s.append("((").append(c.condition).append(") ? column(").append(std::to_string(c.x_column));
      s.append(") : NaN):").append(scaled(c.y_column, c.y_scale));
    }
    if (c.error_column > 0 && c.x_error_column > 0) {
      s.append(":").append(scaled(c.x_error_column, c.error_scale));
    }
    if (c.error_column > 0) s.append(":").append(scaled(c.error_column, c.error_scale * c.y_scale));
    if (c.color_column > 0) s.append(":").append(std::to_string(c.color_column));
    s.append(" with ").append(c.style).append(" title ").append(GnuplotQuote(c.title));
  }
  s += "\n";
  return s;
}

PlotOutcome WritePlot(const PlotSpec& given, const std::string& file, FigureFormat format) {
  const fs::path figure(file);
  const fs::path dir = figure.parent_path().empty() ? fs::path(".") : figure.parent_path();
  // Only curves with something to draw: gnuplot fails on a plot whose every point is NaN.
  PlotSpec plot = given;
  plot.curves.clear();
  for (const PlotCurve& c : given.curves) {
    if (HasFinitePoint(dir / fs::path(c.data_file).filename(), c.x_column, c.y_column)) {
      plot.curves.push_back(c);
    }
  }
  if (plot.curves.empty()) {
    std::error_code ec;
    fs::remove(figure, ec);  // an earlier run's figure would show what this run does not have
    return {false, "no plot " + file + ": its data has no finite value to draw"};
  }
  // The kept script draws the final name; gnuplot runs a copy that draws a temporary one.
  const fs::path script = fs::path(file).replace_extension(".gp");
  {
    std::ofstream out(script);
    out << GnuplotScript(plot, figure.filename().string(), format);
    if (!out) return {false, "cannot write " + script.string()};
  }
  if (!GnuplotAvailable()) return {false, "gnuplot not found on PATH; no plot " + file};
  const fs::path partial =
      dir / (figure.stem().string() + ".partial." + FileExtension(format));
  const fs::path partial_script = dir / (figure.stem().string() + ".partial.gp");
  {
    std::ofstream out(partial_script);
    out << GnuplotScript(plot, partial.filename().string(), format);
  }
  const PlotOutcome outcome =
      RunGnuplot(partial_script.filename().string(), dir.string(), partial.string(), file);
  std::error_code ec;
  fs::remove(partial_script, ec);
  if (outcome.written) RemoveOtherFormat(file, format);
  return outcome;
}

}  // namespace halfcar
