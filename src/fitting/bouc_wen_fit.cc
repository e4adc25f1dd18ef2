#include "fitting/bouc_wen_fit.h"

#include <stdexcept>
#include <string>

#include "base/errors.h"
#include "base/plugin_loader.h"
#include "fitting/fit_plugin_abi.h"
#include "fitting/loop_residual.h"

namespace halfcar {

namespace {

// The plugin's entry point, loaded once per process and kept; base/plugin_loader.h says where
// it is looked for.
HalfcarFitSolveFunction LoadedFitPlugin() {
  static const auto plugin = [] {
    const OpenedPlugin loaded = OpenPlugin("halfcar_ceres_fit.so", "the fit plugin",
                                           "halfcar_fit_abi", FitPluginAbi(), {"halfcar_fit_solve"});
    return std::pair<HalfcarFitSolveFunction, std::string>{
        reinterpret_cast<HalfcarFitSolveFunction>(loaded.Symbol("halfcar_fit_solve")),
        loaded.error};
  }();
  if (plugin.first == nullptr) throw InstallationError(plugin.second);
  return plugin.first;
}

}  // namespace

std::vector<double> ModelForce(const LoopData& loop, const SharedVector& p, double initial_z) {
  LoopResidual residual(loop);
  std::vector<double> force(loop.size());
  residual(p.data(), &initial_z, force.data());
  for (size_t i = 0; i < loop.size(); ++i) force[i] += loop.force[i];
  return force;
}

FitResult FitBoucWen(const std::vector<LoopData>& loops, const FitOptions& options) {
  if (loops.empty()) throw InputError("fit: no loops to fit (expected at least one)");
  if (std::string why; !options.IsValid(&why)) throw std::invalid_argument("FitOptions: " + why);
  const HalfcarFitSolveFunction solve = LoadedFitPlugin();
  FitResult result;
  int reason = 0;
  char error[1024] = "";
  switch (static_cast<FitPluginStatus>(solve(&loops, &options, &result, &reason, error,
                                             sizeof error))) {
    case FitPluginStatus::kOk: return result;
    case FitPluginStatus::kInputError: throw InputError(error);
    case FitPluginStatus::kSolverError:
      throw SolverError(error, static_cast<SolverFailure>(reason));
    case FitPluginStatus::kInvalidArgument: throw std::invalid_argument(error);
    case FitPluginStatus::kInstallationError: throw InstallationError(error);
    case FitPluginStatus::kOtherError: break;
  }
  throw std::runtime_error(std::string("fit: ") + error);
}

}  // namespace halfcar
