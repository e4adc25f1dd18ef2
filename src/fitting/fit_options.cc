#include "fitting/fit_options.h"

#include <cmath>

#include "base/number_text.h"
#include "model/bouc_wen.h"

namespace halfcar {

FitOptions::FitOptions() {
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    lower[p] = DefaultLowerBound(p);
    upper[p] = DefaultUpperBound(p);
  }
}

NumberRule AdmissibleRule(int p) {
  using namespace fit_parameter;
  switch (p) {
    case kStiffness: case kA: return NumberRule::Positive();
    case kAlpha: return NumberRule::Closed(0.0, 1.0);
    case kDamping: return NumberRule::NonNegative();
    case kN: return NumberRule::Closed(1.0, kMaxBoucWenExponent);
    default: return NumberRule::Any();
  }
}

bool FitOptions::IsValid(std::string* why) const {
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    const std::string& name = ParamName(p);
    const NumberRule rule = AdmissibleRule(p);
    if (fixed[p] && !CheckSetting("fixed/" + name, *fixed[p], rule, why)) return false;
    const bool free_lower = std::isinf(lower[p]) && lower[p] < 0;
    const bool free_upper = std::isinf(upper[p]) && upper[p] > 0;
    if (!free_lower && lower[p] != DefaultLowerBound(p) &&
        !CheckSetting("bounds/" + name + "/0", lower[p], rule, why)) {
      return false;
    }
    if (!free_upper && upper[p] != DefaultUpperBound(p) &&
        !CheckSetting("bounds/" + name + "/1", upper[p], rule, why)) {
      return false;
    }
    if (!(upper[p] > lower[p])) {
      // Appended, not "[" + ...: GCC 12 reports a false -Wrestrict for the operator+ chain.
      std::string range = "[";
      range.append(FormatNumber(lower[p])).append(", ").append(FormatNumber(upper[p])).append("]");
      return Invalid(why, NotAllowed("bounds/" + name, range, "lower < upper"));
    }
    if (initial[p] &&
        !CheckSetting("initial/" + name, *initial[p], NumberRule::Closed(lower[p], upper[p]), why)) {
      return false;
    }
  }
  if (fixed_initial_z && !CheckSetting("fixed/initial_z", *fixed_initial_z, NumberRule::Any(), why)) {
    return false;
  }
  if (loss != LossKind::kNone && !CheckSetting("loss/scale", loss_scale, NumberRule::Positive(), why)) {
    return false;
  }
  if (!CheckSetting("starts", starts, NumberRule::Count(1, 50), why) ||
      !CheckSetting("max_iterations", max_iterations, NumberRule::Count(1, 10000), why)) {
    return false;
  }
  bool any_free = !fixed_initial_z.has_value();
  const Gauge gauge = ChooseGauge(*this);
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    any_free = any_free || (!fixed[p] && p != gauge.parameter);
  }
  if (!any_free) {
    return Invalid(why, NotAllowed("fixed", "every parameter", "at least one parameter left to estimate"));
  }
  return true;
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
  for (int p : {fit_parameter::kA, fit_parameter::kStiffness, fit_parameter::kAlpha, fit_parameter::kBeta, fit_parameter::kGamma}) {
    if (options.fixed[p]) return {p, *options.fixed[p], false};
  }
  return {fit_parameter::kA, 1.0, true};
}

}  // namespace halfcar
