#include "fitting/fit_options.h"

namespace halfcar::fitting {

FitOptions::FitOptions() {
  for (int p = 0; p < kNumShared; ++p) {
    lower[p] = DefaultLowerBound(p);
    upper[p] = DefaultUpperBound(p);
  }
}

std::string ToString(LossKind loss) {
  switch (loss) {
    case LossKind::kHuber: return "huber";
    case LossKind::kSoftL1: return "soft_l1";
    case LossKind::kCauchy: return "cauchy";
    default: return "none";
  }
}

Gauge ChooseGauge(const FitOptions& options) {
  for (int p : {kA, kStiffness, kAlpha, kBeta, kGamma}) {
    if (options.fixed[p]) return {p, *options.fixed[p], false};
  }
  return {kA, 1.0, true};
}

}  // namespace halfcar::fitting
