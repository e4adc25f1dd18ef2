#include "spec/scenario_metric.h"

namespace halfcar {

namespace {
constexpr std::string_view kPrefix = "/scenarios/";
}  // namespace

std::string ScenarioMetric(std::string_view name, std::string_view output) {
  std::string out(kPrefix);
  out += name;
  out += output;
  return out;
}

std::string_view ScenarioOf(std::string_view metric) {
  if (metric.substr(0, kPrefix.size()) != kPrefix) return {};
  const std::string_view rest = metric.substr(kPrefix.size());
  return rest.substr(0, rest.find('/'));
}

std::string_view ScenarioOutput(std::string_view metric) {
  const std::string_view name = ScenarioOf(metric);
  if (name.empty()) return metric;
  return metric.substr(kPrefix.size() + name.size());
}

}  // namespace halfcar
