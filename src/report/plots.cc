#include "report/plots.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "report/gnuplot.h"

namespace halfcar {

namespace fs = std::filesystem;

std::string GnuplotScript(const PlotSpec& plot, const std::string& file, FigureFormat format) {
  std::string s;
  s += std::string(GnuplotTerminalLine(format)) + "\n";
  s += "set output " + GnuplotQuote(file) + "\n";
  s += "set datafile separator ','\n";
  s += "set datafile missing 'NaN'\n";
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
    s.append(std::to_string(c.x_column)).append(":").append(std::to_string(c.y_column));
    if (c.error_column > 0) s.append(":").append(std::to_string(c.error_column));
    if (c.color_column > 0) s.append(":").append(std::to_string(c.color_column));
    s.append(" with ").append(c.style).append(" title ").append(GnuplotQuote(c.title));
  }
  s += "\n";
  return s;
}

PlotOutcome WritePlot(const PlotSpec& plot, const std::string& file, FigureFormat format) {
  const fs::path figure(file);
  const fs::path dir = figure.parent_path().empty() ? fs::path(".") : figure.parent_path();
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
