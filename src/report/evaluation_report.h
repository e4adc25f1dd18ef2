#pragma once
// One inner evaluation of a design: the converged equivalent-linear model with its optimal
// preview controller and the rms responses (what `halfcar evaluate` prints).
#include <nlohmann/json.hpp>

#include "solver/statistical_linearization.h"

namespace halfcar {

// The `evaluate` output document: rms tree, performance_index (controlled laws only),
// linearization, controller, spec echo and program version.
nlohmann::json EvaluationToJson(const Design& design, const LinearizationOptions& options,
                                const EquivalentLinearSolution& solution,
                                const nlohmann::json& spec);

// Only the `rms` tree (shared by `evaluate` and `simulate`).
nlohmann::json RmsToJson(const HalfCarResponse& response);

}  // namespace halfcar
