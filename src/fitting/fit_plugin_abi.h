#pragma once
// The interface between halfcar and its fit plugin (src/plugins/ceres_fit), the one part of
// halfcar that calls Ceres. Ceres's sparse back ends (CHOLMOD, SPQR) and glog cost about a
// quarter of every process's start-up; as a plugin they are loaded only by the first fit.
// Unlike the optimizers' C interfaces this one passes halfcar's own types (loops, options and
// the result with its many fields): the plugin is built from the same sources in the same
// build, which its interface version, this version of halfcar and the compiler that built
// it, checks on load.
#include <cstddef>
#include <string>
#include <vector>

#include "base/version.h"
#include "fitting/bouc_wen_fit.h"

namespace halfcar {

// The plugin's interface version: "halfcar-fit-abi-1 <version> <compiler>".
inline std::string FitPluginAbi() {
  return std::string("halfcar-fit-abi-1 ") + kVersion + " " + __VERSION__;
}

// How the plugin's solve ended; every exception stays inside the plugin and comes back as
// one of these with its message (and, for a SolverError, its reason).
enum class FitPluginStatus : int {
  kOk = 0,
  kInputError = 1,
  kSolverError = 2,
  kInvalidArgument = 3,
  kOtherError = 4,
  kInstallationError = 5,
};

extern "C" {
// Returns FitPluginAbi() as the plugin was built (a NUL-terminated string it keeps).
typedef const char* (*HalfcarFitAbiFunction)(void);
// Fits `loops` under `options` (already validated) into *result. On failure `error`
// receives the message (truncated to error_size - 1 bytes) and *reason the SolverFailure.
typedef int (*HalfcarFitSolveFunction)(const std::vector<LoopData>* loops,
                                       const FitOptions* options, FitResult* result,
                                       int* reason, char* error, std::size_t error_size);
}

}  // namespace halfcar
