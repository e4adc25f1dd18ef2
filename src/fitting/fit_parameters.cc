#include "fitting/fit_parameters.h"

#include <cmath>
#include <limits>
#include <vector>

namespace halfcar {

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
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    if (Names()[static_cast<size_t>(p)] == name) return p;
  }
  return -1;
}

double DefaultLowerBound(int p) {
  switch (p) {
    case fit_parameter::kStiffness: case fit_parameter::kAlpha: case fit_parameter::kDamping: case fit_parameter::kA: return 0.0;
    case fit_parameter::kN: return 1.0;
    default: return -kInf;
  }
}

double DefaultUpperBound(int p) {
  switch (p) {
    case fit_parameter::kAlpha: return 1.0;
    case fit_parameter::kN: return 10.0;
    default: return kInf;
  }
}

BoucWenParameters BoucWenOf(const SharedVector& p) {
  return {p[fit_parameter::kA], p[fit_parameter::kBeta], p[fit_parameter::kGamma], p[fit_parameter::kN]};
}

SharedVector RescaleHysteresis(const SharedVector& p, double new_A) {
  const double s = new_A / p[fit_parameter::kA];
  SharedVector q = p;
  const double elastic = p[fit_parameter::kAlpha] * p[fit_parameter::kStiffness];
  const double hysteretic = (1.0 - p[fit_parameter::kAlpha]) * p[fit_parameter::kStiffness] / s;
  q[fit_parameter::kA] = new_A;
  q[fit_parameter::kBeta] = p[fit_parameter::kBeta] * std::pow(s, 1.0 - p[fit_parameter::kN]);
  q[fit_parameter::kGamma] = p[fit_parameter::kGamma] * std::pow(s, 1.0 - p[fit_parameter::kN]);
  q[fit_parameter::kStiffness] = elastic + hysteretic;
  q[fit_parameter::kAlpha] = elastic / q[fit_parameter::kStiffness];
  return q;
}

}  // namespace halfcar
