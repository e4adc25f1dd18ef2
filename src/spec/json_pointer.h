#pragma once
// Study variables and metrics are named by JSON Pointer (RFC 6901): a variable is a numeric
// field of the design document (/control/preview_distance), a metric a number in the
// `evaluate` output (/rms/body/heave_acceleration).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace halfcar {

// Why `pointer` cannot name a design variable in `design`, or empty if it can: it must be a
// syntactically valid pointer whose parent is an object and whose target, if present, is a
// number (an absent key is allowed, e.g. an optional field left at its default; the design
// reader then decides whether the key is known). The parent may also be absent when it is one
// of `optional_objects` and its own parent is an object: ApplyVariables then creates it.
std::string CheckVariablePointer(const nlohmann::json& design, const std::string& pointer,
                                 const std::vector<std::string>& optional_objects = {});

// Sets the numbers at `pointers` to `values` (same length) in a copy of `design`.
nlohmann::json ApplyVariables(const nlohmann::json& design,
                              const std::vector<std::string>& pointers,
                              const std::vector<double>& values);

// The number at `pointer` in `document`, or nothing if the pointer is malformed, does not
// resolve or names something other than a number.
std::optional<double> ReadMetric(const nlohmann::json& document, const std::string& pointer);

// Pointers to every number in `document` (depth first, keys in order), skipping arrays and the
// subtrees named in `skip` (e.g. "/spec").
std::vector<std::string> NumericLeaves(const nlohmann::json& document,
                                       const std::vector<std::string>& skip = {});

// Canonical text of a design: keys sorted, shortest round-trip numbers, no whitespace. Two
// designs are the same evaluation exactly when their canonical texts are equal.
std::string CanonicalDesignText(const nlohmann::json& design);

}  // namespace halfcar
