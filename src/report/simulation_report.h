#pragma once
// The `simulate` output: JSON result document and the optional CSV histories.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/evaluation_report.h"
#include "simulation/design_simulation.h"

namespace halfcar {

// The simulate document: every output simulate gives (the output table's rows marked
// kSimulate) under the evaluate document's pointers (rms, comfort, road_holding,
// working_space, health), their standard errors under <tree>_stderr and 95 % intervals as
// [lower, upper] under <tree>_ci95; units; equivalent_linear (the evaluate document);
// band_limited_linear (the response outputs of the same closed loop on the band-limited
// road); deviation (SimulationDeviation); warnings (the design's plausibility warnings,
// solver/plausibility.h, and the deviation's when outputs are beyond it); monte_carlo
// (settings and run facts), realizations, seed, spec, version.
nlohmann::json SimulationToJson(const Design& design, const MonteCarloOptions& options,
                                const DesignSimulation& simulation, const nlohmann::json& spec);

// How far the Monte Carlo lies from the band-limited linear reference, output by output:
// `relative`, Monte Carlo over reference minus 1, and `standard_errors`, the difference in
// Monte Carlo standard errors (trees shaped as the outputs; null where undefined: a zero
// reference, a zero standard error); `beyond`, the outputs farther than both
// kDeviationStandardErrors and kDeviationRelative; `summary`, one line saying so (or naming
// the largest deviation when none is beyond).
inline constexpr double kDeviationStandardErrors = 3.0;
inline constexpr double kDeviationRelative = 0.05;
struct SimulationDeviation {
  nlohmann::json block;  // {relative, standard_errors, beyond, summary}
  bool beyond = false;   // some output is beyond both thresholds
  std::string summary;
};
SimulationDeviation DeviationOf(const Design& design, const DesignSimulation& simulation);

// The Monte Carlo point of a study's figures: the simulated /rms tree as `rms` and
// `rms_stderr`, and the same tree of the equivalent-linear and band-limited linear responses
// as `equivalent_linear` and `band_limited_linear`, with realizations and wall_time.
nlohmann::json MonteCarloPointToJson(const Design& design, const DesignSimulation& simulation);

// A verified design of a study (study.verify): every output simulate gives, as the evaluate
// document's trees under `monte_carlo`, their standard errors under `monte_carlo_stderr`, and
// the same outputs of the equivalent-linear and band-limited linear responses under
// `equivalent_linear` and `band_limited_linear`, with realizations and wall_time.
nlohmann::json VerificationPointToJson(const Design& design, const DesignSimulation& simulation);

// The response outputs of the linear closed loop for the band-limited road, evaluate-shaped.
nlohmann::json BandLimitedToJson(const Design& design, const DesignSimulation& simulation);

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
