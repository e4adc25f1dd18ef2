#include "fitting/fit_parameters.h"

#include <cmath>
#include <limits>
#include <vector>

namespace halfcar::fitting {

namespace {
const std::vector<std::string>& Names() {
  static const std::vector<std::string> names = {"stiffness", "alpha", "damping", "A",
                                                 "beta",      "gamma", "n",       "force_offset"};
  return names;
}
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

const std::string& ParamName(int p) { return Names().at(static_cast<size_t>(p)); }

int ParamIndex(const std::string& name) {
  for (int p = 0; p < kNumShared; ++p) {
    if (Names()[static_cast<size_t>(p)] == name) return p;
  }
  return -1;
}

double DefaultLowerBound(int p) {
  switch (p) {
    case kStiffness: case kAlpha: case kDamping: case kA: return 0.0;
    case kN: return 1.0;
    default: return -kInf;
  }
}

double DefaultUpperBound(int p) {
  switch (p) {
    case kAlpha: return 1.0;
    case kN: return 10.0;
    default: return kInf;
  }
}

BoucWenParameters BoucWenOf(const SharedVector& p) {
  return {p[kA], p[kBeta], p[kGamma], p[kN]};
}

SharedVector RescaleHysteresis(const SharedVector& p, double new_A) {
  const double s = new_A / p[kA];
  SharedVector q = p;
  const double elastic = p[kAlpha] * p[kStiffness];
  const double hysteretic = (1.0 - p[kAlpha]) * p[kStiffness] / s;
  q[kA] = new_A;
  q[kBeta] = p[kBeta] * std::pow(s, 1.0 - p[kN]);
  q[kGamma] = p[kGamma] * std::pow(s, 1.0 - p[kN]);
  q[kStiffness] = elastic + hysteretic;
  q[kAlpha] = elastic / q[kStiffness];
  return q;
}

}  // namespace halfcar::fitting
