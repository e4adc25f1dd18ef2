#include "optimization/optimizer_backend.h"

#include <array>
#include <stdexcept>

namespace halfcar::internal {

std::string OptimizerBackend::CheckAlgorithm(const std::string& algorithm) const {
  if (algorithm.empty()) return "";
  return std::string(name()) + " takes no algorithm";
}

std::span<const OptimizerBackend* const> OptimizerBackends() {
  static const std::array<const OptimizerBackend*, 2> backends = {&IpoptBackend(), &NloptBackend()};
  return backends;
}

const OptimizerBackend* FindOptimizerBackend(std::string_view name) {
  for (const OptimizerBackend* b : OptimizerBackends()) {
    if (b->name() == name) return b;
  }
  return nullptr;
}

const OptimizerBackend& BackendOf(const OptimizerOptions& options) {
  const OptimizerBackend* b = FindOptimizerBackend(options.library);
  if (!b) throw std::invalid_argument("OptimizerOptions: no optimizer library \"" + options.library + "\"");
  return *b;
}

}  // namespace halfcar::internal
