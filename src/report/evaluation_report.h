#pragma once
// One inner evaluation of a design: the converged equivalent-linear model with its optimal
// preview controller and the rms responses (what `halfcar evaluate` prints).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "solver/sensitivity.h"
#include "solver/statistical_linearization.h"

namespace halfcar {

// The `evaluate` output document: rms tree, performance_index (controlled laws only),
// linearization, controller, spec echo and program version.
// With `gradient`, the document gains its "gradient" block (GradientToJson).
nlohmann::json EvaluationToJson(const Design& design, const LinearizationOptions& options,
                                const EquivalentLinearSolution& solution,
                                const nlohmann::json& spec,
                                const DesignSensitivity* gradient = nullptr);

// Only the `rms` tree (shared by `evaluate` and `simulate`).
nlohmann::json RmsToJson(const HalfCarResponse& response);
// The rms-shaped tree of one value per output (output:: order): rms, standard errors, ...
nlohmann::json OutputTreeToJson(const Eigen::Ref<const Eigen::VectorXd>& values);

// The outputs of `evaluate` that have exact derivatives, by JSON Pointer: the rms tree, the
// performance index (controlled designs), the equivalent coefficients.
std::vector<std::string> DifferentiableOutputs(bool controlled);
// "gradient": {output pointer: {spec pointer: value}} for every differentiable output.
nlohmann::json GradientToJson(const DesignSensitivity& sensitivity, bool controlled);

}  // namespace halfcar
