#pragma once
// The names of a multi-scenario study's metrics (docs/studies.md): an output pointer in one
// scenario, /scenarios/<name><output>, or an aggregate over all of them,
// /scenarios/<max|mean|weighted><output>. A per_scenario variable's column is named the same
// way after its design path.
#include <string>
#include <string_view>

namespace halfcar {

// /scenarios/<name><output>.
std::string ScenarioMetric(std::string_view name, std::string_view output);
// The scenario's (or aggregate's) name of a metric, empty if it has no /scenarios/ prefix.
std::string_view ScenarioOf(std::string_view metric);
// The metric without its /scenarios/<name> prefix (the metric itself if it has none).
std::string_view ScenarioOutput(std::string_view metric);

}  // namespace halfcar
