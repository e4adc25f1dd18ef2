#pragma once
// The result documents' output blocks, written from the output table (solver/output_table.h):
// the `evaluate` document, the output trees simulate shares with it, the gradient block, the
// units and the plot labels.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/design_evaluation.h"

namespace halfcar {

// Writes the values of the layout's entries that `keep` accepts (all when null) into `out` at
// their pointers, creating objects along the way: numbers, counts as integers, labels as
// their text, matrices as nested arrays. With `suffix`, the pointer's first token gains it
// ("/rms/front/..." to "/rms_stderr/front/...").
using EntryFilter = std::function<bool(const OutputLayout::Entry&)>;
void WriteOutputs(const OutputLayout& layout, const std::vector<double>& values,
                  nlohmann::json& out, const EntryFilter& keep = nullptr,
                  std::string_view suffix = "");

// The `evaluate` output document: every output of the evaluation, its "gradient" block when
// the evaluation has derivatives, "units" ({pointer: unit} of every number in the document),
// the spec echo (`spec`, unless null) and the program version.
nlohmann::json EvaluationToJson(const DesignEvaluation& evaluation, const nlohmann::json& spec);

// "gradient": {output pointer: {spec pointer: value}} for the evaluation's differentiable
// outputs.
nlohmann::json GradientToJson(const DesignEvaluation& evaluation);

// {pointer: unit} of the numeric outputs `keep` accepts, with `suffix` as in WriteOutputs.
nlohmann::json UnitsOf(const OutputLayout& layout, const EntryFilter& keep = nullptr,
                       std::string_view suffix = "");

// The axis label of a metric (a JSON Pointer into the evaluate output): the quantity and its
// unit, "rms front tyre deflection [m]", "ISO 2631-1 total value at driver [m/s²]"; the
// pointer itself for anything the output table does not name.
std::string MetricLabel(const std::string& pointer);
// The label of the metric times `scale` (a figure's y_scale): the unit with an SI prefix where
// one fits ("rms front suspension stroke [mm]" for 1000, m/s² to mm/s², N to kN for 1e-3),
// else the factor in the unit ("[0.01 -]") or, where its reciprocal is no short number, on the
// value ("[m] x 3"); the pointer with its factor ("1000 x /no/such/output") when the metric
// has no label.
std::string MetricLabel(const std::string& pointer, double scale);
// The axis label of a design field by its JSON Pointer ("front damping [N s/m]", "ISO 8608
// road class"); the path itself for anything else.
std::string VariableLabel(const std::string& path);
// A value of that field in words, for a legend: "preview distance = 2 m", "ISO 8608 road
// class = C" (a choice field's value is its index, design_pointer.h); "path = value" for
// anything else.
std::string VariableValueLabel(const std::string& path, double value);
// The SI unit of a design field ("N s/m"; "" for a field of strings or an unknown path) and
// of an output ("m/s²"; "" for a label or anything the output table does not name).
std::string VariableUnit(const std::string& path);
std::string MetricUnit(const std::string& pointer);

// Whether the output at `pointer` (any design's) has an exact derivative.
bool IsDifferentiableOutput(const std::string& pointer);

}  // namespace halfcar
