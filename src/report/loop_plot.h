#pragma once
// Figure (SVG or PNG) of measured against fitted force–displacement loops, drawn by gnuplot.
#include <string>
#include <vector>

#include "fitting/loop_data.h"
#include "report/gnuplot.h"

namespace halfcar {

using PlotOutcome = PlotOutcome;

// Writes `file` in `format` (via a temporary name, so no partial image remains). A missing or
// failing gnuplot is reported in the outcome, never thrown: the fit itself stands.
PlotOutcome WriteLoopPlot(const LoopData& loop, const std::vector<double>& model_force,
                          const std::string& file, const std::string& title,
                          FigureFormat format);

}  // namespace halfcar
