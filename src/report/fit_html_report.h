#pragma once
// report.html of a fit (`halfcar fit`): the fitted Bouc–Wen parameters with their standard
// errors and units, the fit quality per loop and overall, the solver's summary and warnings,
// each loop's measured and fitted force against displacement as an interactive chart
// (Vega-Lite), and the provenance (version, the fit spec as given). Self-contained as a
// study's report (html_page.h).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fitting/loop_data.h"
#include "report/chart_library.h"

namespace halfcar {

// Most samples of a loop the chart holds (an even sample beyond, which its title says).
inline constexpr size_t kReportLoopPoints = 5000;

// The Vega-Lite specs of the loops: measured points and the fitted loop.
std::vector<nlohmann::json> FitCharts(const std::vector<LoopData>& loops,
                                      const std::vector<std::vector<double>>& model_force);

// The page of a fit result document (report/fit_report.h) and the loops it was fitted to.
std::string FitReportHtml(const nlohmann::json& document, const std::vector<LoopData>& loops,
                          const std::vector<std::vector<double>>& model_force,
                          const ChartLibrary& library);

// Writes `file` atomically (InputError when it cannot be written).
void WriteFitReport(const std::string& file, const nlohmann::json& document,
                    const std::vector<LoopData>& loops,
                    const std::vector<std::vector<double>>& model_force);

}  // namespace halfcar
