#pragma once
// Richardson-extrapolated finite differences of a vector function of one design field, the
// reference the exact derivatives are tested against: central differences over 1e-3 and
// 5e-4 of the value, extrapolated (error O(h^4)); at a value of 0, where a field's range
// starts (a preview distance, a weight), second-order one-sided differences over 1e-4 of
// `scale_at_zero`, extrapolated (error O(h^3)).
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "model/design_parameter.h"

namespace halfcar::testing {

// The scale on which an output changes with a parameter that sits at 0: 1 for the preview
// distance [m]; for an acceleration weight q the value at which q a^2 matches the control
// force's cost rho u^2 (R = rho + q D^2, with D = 1/M for heave and L/I for pitch, both per
// N): there the controller changes its nature. 5e-9 kg^2 ... ~2e-3 s^4/m^2 on the seed.
inline double ScaleAtZero(const Design& d, DesignParameter p) {
  const double rho = std::min(d.control.front.control_force, d.control.rear.control_force);
  const double M = d.vehicle.sprung_mass, I = d.vehicle.pitch_inertia, L = d.vehicle.wheelbase();
  if (p.field == DesignField::kWeightHeaveAcceleration) return rho * M * M;
  if (p.field == DesignField::kWeightPitchAcceleration) return rho * I * I / (L * L);
  return 1.0;
}

// f: Design -> a fixed-size Eigen vector or matrix.
template <typename F>
auto RichardsonDerivative(const Design& d, DesignParameter p, double scale_at_zero, F f) {
  using Value = decltype(f(d));
  const double x = ValueOf(d, p);
  auto at = [&](double value) -> Value {
    Design e = d;
    ValueOf(e, p) = value;
    return f(e);
  };
  if (x == 0.0) {
    const double h = 1e-4 * scale_at_zero;
    const Value f0 = at(0), f1 = at(h / 2), f2 = at(h), f4 = at(2 * h);
    const Value Dh = (-3 * f0 + 4 * f2 - f4) / (2 * h);
    const Value Dh2 = (-3 * f0 + 4 * f1 - f2) / h;
    return Value((4 * Dh2 - Dh) / 3);
  }
  const double h = 1e-3 * std::abs(x);
  const Value Dh = (at(x + h) - at(x - h)) / (2 * h);
  const Value Dh2 = (at(x + h / 2) - at(x - h / 2)) / h;
  return Value((4 * Dh2 - Dh) / 3);
}

}  // namespace halfcar::testing
