#pragma once
// The fit result document (docs/fitting.md): parameters with standard errors and
// correlation, fit quality, solver summary, and `bouc_wen` / `suspension` blocks in the
// design spec's form, which a spec can take with "from_fit".
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fitting/bouc_wen_fit.h"
#include "spec/fit_spec.h"

namespace halfcar {

// `plots[i]` is the plot file of loop i as written (empty when none); `warnings` are added
// to the fit's own.
nlohmann::json FitReportJson(const FitSpec& spec, const nlohmann::json& spec_json,
                             const FitResult& result, const std::vector<std::string>& plots,
                             const std::vector<std::string>& warnings);

}  // namespace halfcar
