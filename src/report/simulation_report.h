#pragma once
// The `simulate` output: JSON result document and the optional CSV histories.
#include <string>

#include <nlohmann/json.hpp>

#include "simulation/design_simulation.h"

namespace halfcar {

// rms-shaped tree (as in `evaluate`) from a vector in output:: ordering.
nlohmann::json OutputVectorToJson(const Eigen::Ref<const Eigen::VectorXd>& values);

// The simulate document: rms, rms_stderr, rms_ci95, equivalent_linear (the evaluate result),
// band_limited_linear, monte_carlo (settings and run facts), realizations, seed, spec, version.
nlohmann::json SimulationToJson(const Design& design, const LinearizationOptions& linearization,
                                const MonteCarloOptions& options,
                                const DesignSimulation& simulation, const nlohmann::json& spec);

// Writes DIR/first_realization.csv (time histories of realization 0) and DIR/road_psd.csv
// (Welch estimate of the front road displacement and velocity PSD next to the target), each
// atomically. Returns the Welch segment length used.
int WriteHistories(const std::string& dir, const Design& design, const MonteCarloOptions& options,
                   const FirstRealization& first);

}  // namespace halfcar
