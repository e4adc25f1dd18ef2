#pragma once
// The `simulate` output: JSON result document and the optional CSV histories.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/evaluation_report.h"
#include "simulation/design_simulation.h"

namespace halfcar {

// The simulate document: rms, rms_stderr, rms_ci95, equivalent_linear (the evaluate result),
// band_limited_linear, monte_carlo (settings and run facts), realizations, seed, spec, version.
nlohmann::json SimulationToJson(const Design& design, const LinearizationOptions& linearization,
                                const MonteCarloOptions& options,
                                const DesignSimulation& simulation, const nlohmann::json& spec);

// Named columns of numbers, one row per sample (the histories' CSV files hold them).
struct NumberTable {
  std::vector<std::string> columns;  // names with their units, e.g. "time_s"
  Eigen::MatrixXd values;            // rows x columns
};

// The time histories of realization 0 (road, inputs, demanded force, outputs), one row per
// time step.
NumberTable FirstRealizationTable(const FirstRealization& first);

// Welch estimate of realization 0's front road displacement and velocity PSD next to the
// target (paper Fig. 9), one row per frequency. `segment` (optional) receives the Welch
// segment length used.
NumberTable RoadPsdTable(const Design& design, const MonteCarloOptions& options,
                         const FirstRealization& first, int* segment = nullptr);

// The tables as CSV (9 significant digits), written atomically.
void WriteFirstRealizationCsv(const std::string& file, const FirstRealization& first);
// Returns the Welch segment length used.
int WriteRoadPsdCsv(const std::string& file, const Design& design,
                    const MonteCarloOptions& options, const FirstRealization& first);

// Writes DIR/first_realization.csv and DIR/road_psd.csv (the two above).
int WriteHistories(const std::string& dir, const Design& design, const MonteCarloOptions& options,
                   const FirstRealization& first);

}  // namespace halfcar
