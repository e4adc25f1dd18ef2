#include "fitting/fit_plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace halfcar {

namespace {

std::string Short(double value, int digits = 3) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

}  // namespace

std::vector<std::string> FitPlausibilityWarnings(const std::vector<LoopData>& loops,
                                                 const FitResult& result) {
  std::vector<std::string> out;
  double largest_x = 0, largest_force = 0;
  size_t x_loop = 0;
  for (size_t l = 0; l < loops.size(); ++l) {
    for (double x : loops[l].displacement) {
      if (std::abs(x) > largest_x) largest_x = std::abs(x), x_loop = l;
    }
    for (double f : loops[l].force) largest_force = std::max(largest_force, std::abs(f));
  }
  if (largest_x > fit_plausibility::kMaxDisplacement) {
    out.push_back("largest displacement " + Short(largest_x) + " m (" + loops[x_loop].source +
                  ") is above " + Short(fit_plausibility::kMaxDisplacement) +
                  " m, more than a suspension's travel: is it in mm? The fit takes metres");
  }
  if (!loops.empty() && largest_force < fit_plausibility::kMinForce) {
    out.push_back("largest force " + Short(largest_force) + " N is below " +
                  Short(fit_plausibility::kMinForce) + " N: is it in kN? The fit takes newtons");
  }
  const double k = result.parameters[fit_parameter::kStiffness];
  if (k < fit_plausibility::kMinStiffness) {
    out.push_back("fitted stiffness " + Short(k) + " N/m is below " +
                  Short(fit_plausibility::kMinStiffness, 6) +
                  " N/m, far below any road vehicle's spring: displacement in mm or force in kN? "
                  "(a factor 1000 in either gives this)");
  }
  return out;
}

}  // namespace halfcar
