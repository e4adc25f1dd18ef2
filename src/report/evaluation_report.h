#pragma once
// One inner evaluation of a design: the converged equivalent-linear model with its optimal
// preview controller and the rms responses (what `halfcar evaluate` prints).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "response/ride_metrics.h"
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

// Adds the ride measures to an evaluate-shaped document: the weighted and point entries of
// `rms`, and the `comfort`, `road_holding` and `working_space` trees.
void AddRideMetrics(const RideMetrics& ride, nlohmann::json& out);
// The resolved road: {"roughness", "iso8608_class", "speed"}; the class is the one the
// spec named, or the one whose band holds the roughness.
nlohmann::json RoadToJson(const RoadParameters& road);

// Only the `rms` tree (shared by `evaluate` and `simulate`).
nlohmann::json RmsToJson(const HalfCarResponse& response);
// The rms-shaped tree of one value per output (output:: order): rms, standard errors, ...
nlohmann::json OutputTreeToJson(const Eigen::Ref<const Eigen::VectorXd>& values);

// The axis label of a metric (a JSON Pointer into the evaluate output): the quantity and its
// unit, "rms front tyre deflection [m]", "ISO 2631-1 total value at driver [m/s²]"; the
// pointer itself for anything else.
std::string MetricLabel(const std::string& pointer);
// The label of the metric times `scale` (a figure's y_scale): the unit with an SI prefix where
// one fits ("rms front suspension stroke [mm]" for 1000, m/s² to mm/s², N to kN for 1e-3),
// else the factor in the unit ("[0.01 -]") or, where its reciprocal is no short number, on the
// value ("[m] x 3"); the pointer with its factor ("1000 x /controller/spectral_abscissa") when
// the metric has no label.
std::string MetricLabel(const std::string& pointer, double scale);
// The axis label of a design field by its JSON Pointer ("front damping [N s/m]"); the path
// itself for anything else.
std::string VariableLabel(const std::string& path);

// The outputs of `evaluate` that have exact derivatives, by JSON Pointer: the rms tree, the
// performance index (controlled designs), the equivalent coefficients.
std::vector<std::string> DifferentiableOutputs(bool controlled);
// "gradient": {output pointer: {spec pointer: value}} for every differentiable output.
nlohmann::json GradientToJson(const DesignSensitivity& sensitivity, bool controlled);

}  // namespace halfcar
