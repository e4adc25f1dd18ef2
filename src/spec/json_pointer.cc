#include "spec/json_pointer.h"

#include <algorithm>
#include <stdexcept>

#include "spec/json_reader.h"

namespace halfcar {

namespace {

std::optional<nlohmann::json::json_pointer> ParsePointer(const std::string& pointer) {
  if (pointer.empty() || pointer.front() != '/') return std::nullopt;
  try {
    return nlohmann::json::json_pointer(pointer);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

void CollectLeaves(const nlohmann::json& node, const std::string& path,
                   const std::vector<std::string>& skip, std::vector<std::string>& out) {
  if (std::find(skip.begin(), skip.end(), path) != skip.end()) return;
  if (node.is_number()) {
    out.push_back(path);
  } else if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      CollectLeaves(value, path + "/" + PointerToken(key), skip, out);
    }
  }
}

nlohmann::json AllNumbersAsDouble(const nlohmann::json& node) {
  if (node.is_number_integer() || node.is_number_unsigned()) return node.get<double>();
  if (node.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : node.items()) out[key] = AllNumbersAsDouble(value);
    return out;
  }
  if (node.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& value : node) out.push_back(AllNumbersAsDouble(value));
    return out;
  }
  return node;
}

}  // namespace

std::string CheckVariablePointer(const nlohmann::json& design, const std::string& pointer,
                                 const std::vector<std::string>& optional_objects) {
  const auto parsed = ParsePointer(pointer);
  if (!parsed) return "a JSON Pointer starting with '/' (e.g. /control/preview_distance)";
  const auto parent = parsed->parent_pointer();
  const bool creatable = !parent.empty() && !design.contains(parent) &&
                         std::find(optional_objects.begin(), optional_objects.end(),
                                   parent.to_string()) != optional_objects.end() &&
                         design.contains(parent.parent_pointer()) &&
                         design.at(parent.parent_pointer()).is_object();
  if (creatable) return {};
  if (!design.contains(parent) || !design.at(parent).is_object()) {
    return "a pointer to a numeric field of the design; " +
           (parent.empty() ? std::string("the root") : parent.to_string()) +
           " is not an object of the design";
  }
  if (design.contains(*parsed) && !design.at(*parsed).is_number()) {
    return "a pointer to a numeric field of the design; it names a " +
           std::string(design.at(*parsed).type_name());
  }
  return {};
}

nlohmann::json ApplyVariables(const nlohmann::json& design,
                              const std::vector<std::string>& pointers,
                              const std::vector<double>& values) {
  if (pointers.size() != values.size()) {
    throw std::invalid_argument("ApplyVariables: pointers and values differ in length");
  }
  nlohmann::json out = design;
  for (size_t i = 0; i < pointers.size(); ++i) {
    out[nlohmann::json::json_pointer(pointers[i])] = values[i];
  }
  return out;
}

std::optional<double> ReadMetric(const nlohmann::json& document, const std::string& pointer) {
  const auto parsed = ParsePointer(pointer);
  if (!parsed || !document.contains(*parsed)) return std::nullopt;
  const auto& value = document.at(*parsed);
  if (!value.is_number()) return std::nullopt;
  return value.get<double>();
}

std::vector<std::string> NumericLeaves(const nlohmann::json& document,
                                       const std::vector<std::string>& skip) {
  std::vector<std::string> out;
  CollectLeaves(document, "", skip, out);
  return out;
}

std::string CanonicalDesignText(const nlohmann::json& design) {
  // nlohmann::json objects are std::map-backed (sorted keys) and dump() writes the shortest
  // text that reads back to the same double; integers become doubles so that 1290 from the
  // spec and 1290.0 from a variable are the same design.
  return AllNumbersAsDouble(design).dump();
}

}  // namespace halfcar
