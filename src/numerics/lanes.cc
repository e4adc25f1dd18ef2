#include "numerics/lanes.h"

#include <atomic>

namespace halfcar {

namespace {
std::atomic<bool> force_baseline{false};
}  // namespace

bool UseAvx2Variants() {
#ifdef HALFCAR_HAVE_AVX2_VARIANTS
  static const bool have = __builtin_cpu_supports("avx2");
  return have && !force_baseline.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

void ForceBaselineVariants(bool force) { force_baseline = force; }

const char* ActiveVariants() { return UseAvx2Variants() ? "avx2" : "baseline"; }

}  // namespace halfcar
