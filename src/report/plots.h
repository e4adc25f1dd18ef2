#pragma once
// Figures (PNG or SVG) of study results drawn by gnuplot from the CSV files the study writes.
// The gnuplot script is kept next to the figure (<stem>.gp) so it can be restyled by hand.
// A missing or failing gnuplot is reported in the outcome, never thrown: the CSV stands.
#include <string>
#include <vector>

#include "report/gnuplot.h"

namespace halfcar {

struct PlotCurve {
  std::string data_file;  // CSV with a header row (read with ',' separator, header skipped)
  int x_column = 1;       // 1-based
  int y_column = 2;
  std::string title;
  std::string style = "linespoints";  // gnuplot `with` clause, e.g. "points pt 7"
  int error_column = 0;   // > 0: x:y:error (for `yerrorbars`), or x:y:x_error:error
  int x_error_column = 0; // > 0 with error_column: x:y:x_error:error (for `xyerrorbars`)
  double y_scale = 1;     // the plotted y (and its error) is the column's value times this
  double error_scale = 1; // the plotted errors are the columns' values times this (e.g. 2 for
                          // bars of two standard errors from a column of standard errors)
  int color_column = 0;   // > 0: x:y:colour (for a `palette` style)
  std::string condition = "";  // a gnuplot expression: only the rows where it holds are drawn
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotCurve> curves;
  bool log_x = false, log_y = false;
  // gnuplot `set key` placement: outside the data, below the axes, so that a legend never
  // covers a curve.
  std::string key = "outside below center horizontal height 1";
  std::string settings;           // extra gnuplot commands before `plot` (e.g. a range)
};

using PlotOutcome = PlotOutcome;

// The colours of the figures' curves, in order: the Okabe-Ito palette, which readers with
// any common colour-vision deficiency tell apart, without its yellow (hard to see on white).
// Seven colours; the k-th curve takes colour k mod 7.
const char* PlotColour(int k);

// The gnuplot script that draws `plot` into `file` in `format`.
std::string GnuplotScript(const PlotSpec& plot, const std::string& file,
                          FigureFormat format = FigureFormat::kPng);

// Writes <file without its extension>.gp and runs gnuplot on it; the figure appears
// atomically. A curve whose data file has no finite point is left out; a plot with none left
// is not drawn, and the outcome says so in one line (gnuplot would fail on it).
PlotOutcome WritePlot(const PlotSpec& plot, const std::string& file,
                      FigureFormat format = FigureFormat::kPng);

}  // namespace halfcar
