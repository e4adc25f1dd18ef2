#pragma once
// The charts of a study's report as Vega-Lite specs (v5), each with its data inline, so that
// the same specs feed the report page and a notebook (Python's StudyResult.charts(); JupyterLab
// renders them as application/vnd.vegalite.v5+json, Altair reads them with Chart.from_dict):
//   pareto        the front over the cloud of all evaluations, the knee, and the Monte Carlo
//                 points of verification.csv with error bars of 2 standard errors;
//   <figure>      each sweep figure, one series per value, with verification.csv's points;
//   <mc figure>   each Monte Carlo figure: equivalent-linear and band-limited lines, the
//                 simulated rms with error bars of 2 standard errors; the road PSD figure;
//   convergence   optimize: the best feasible objective after each evaluation;
//   optimum_<..>  optimize with for_each: each optimal variable and objective per value.
// Every axis and tooltip names its quantity and unit from the output table. Each spec carries
// "name", "title" and "usermeta": {"halfcar": {"kind", "source" (the CSV file it draws),
// "select" (clicking a point selects its evaluation)}}.
#include <vector>

#include <nlohmann/json.hpp>

#include "study/study_folder.h"

namespace halfcar {

std::vector<nlohmann::json> StudyCharts(const StudyFolder& folder);

// The label of a column of the study's tables: the metric's or design field's quantity and
// unit ("rms front tyre deflection [m]", "front damping [N s/m]"), else the name itself.
std::string ColumnLabel(const std::string& name);

}  // namespace halfcar
