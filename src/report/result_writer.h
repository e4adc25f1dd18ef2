#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace halfcar {

// Writes a result document to `file` atomically, or to stdout when `file` is empty.
void WriteJsonResult(const nlohmann::json& result, const std::string& file);

}  // namespace halfcar
