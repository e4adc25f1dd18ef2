#pragma once
// A spec document that no longer depends on the directory it was read from: what
// `load_spec` of the Python module returns, so that an edited copy evaluates anywhere.
#include <string>

#include <nlohmann/json.hpp>

namespace halfcar {

// Resolves the file references of `document` as the readers do against `base_dir` (the spec
// file's directory, "" for the current one): a `base` spec is merged into the design blocks
// (study_spec.h MergeDesignBlocks) and dropped; `from_fit` of either axle and the `file` of
// each fit loop become absolute paths. Everything else is kept as written; nothing is
// validated beyond what resolving needs (a missing `base` file is an InputError at /base).
nlohmann::json ResolveFileReferences(const nlohmann::json& document, const std::string& base_dir);

// ReadJsonFile, then ResolveFileReferences against the file's directory.
nlohmann::json LoadSpecDocument(const std::string& file);

}  // namespace halfcar
