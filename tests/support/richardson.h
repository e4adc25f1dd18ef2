#pragma once
// Richardson-extrapolated finite differences of a vector function of one design field, the
// reference the exact derivatives are tested against: central differences over 1e-3 and
// 5e-4 of the value, extrapolated (error O(h^4)); at a value of 0, where a field's range
// starts (a preview distance, a weight), second-order one-sided differences over 1e-4 of
// `scale_at_zero`, extrapolated (error O(h^3)).
#include <cmath>

#include <Eigen/Core>

#include "model/design_parameter.h"

namespace halfcar::testing {

template <typename F>
Eigen::VectorXd RichardsonDerivative(const Design& d, DesignParameter p, double scale_at_zero, F f) {
  const double x = ValueOf(d, p);
  auto at = [&](double value) -> Eigen::VectorXd {
    Design e = d;
    ValueOf(e, p) = value;
    return f(e);
  };
  if (x == 0.0) {
    const double h = 1e-4 * scale_at_zero;
    const Eigen::VectorXd f0 = at(0), f1 = at(h / 2), f2 = at(h), f4 = at(2 * h);
    const Eigen::VectorXd Dh = (-3 * f0 + 4 * f2 - f4) / (2 * h);
    const Eigen::VectorXd Dh2 = (-3 * f0 + 4 * f1 - f2) / h;
    return (4 * Dh2 - Dh) / 3;
  }
  const double h = 1e-3 * std::abs(x);
  const Eigen::VectorXd Dh = (at(x + h) - at(x - h)) / (2 * h);
  const Eigen::VectorXd Dh2 = (at(x + h / 2) - at(x - h / 2)) / h;
  return (4 * Dh2 - Dh) / 3;
}

}  // namespace halfcar::testing
