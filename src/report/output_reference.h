#pragma once
// The output table (solver/output_table.h) as a reference for people: one JSON object per
// row (what `halfcar outputs --format json` prints and Python's halfcar.outputs() returns),
// and the Markdown tables docs/spec.md and docs/simulation.md carry (a test keeps them equal
// to what `halfcar outputs` prints).
#include <string>

#include <nlohmann/json.hpp>

namespace halfcar {

// [{"name", "unit", "label", "description", "commands": ["evaluate", "simulate"],
//   "differentiable", "kind", "labels" (label rows), "controlled_only"}, ...] in table order.
nlohmann::json OutputTableToJson();

// A Markdown table (pointer, unit, description, exact derivative) of the rows `command`
// (kEvaluate or kSimulate) gives.
std::string OutputTableMarkdown(unsigned command);

}  // namespace halfcar
