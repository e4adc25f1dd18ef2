#pragma once
// Richardson-extrapolated finite differences of a vector function of one design field, the
// reference the exact derivatives are tested against: central differences over 1e-3 and
// 5e-4 of the value, extrapolated (error O(h^4)); at a value of 0, where a field's range
// starts (a preview distance, a weight), second-order one-sided differences over 1e-4 of
// `scale_at_zero`, extrapolated (error O(h^3)). The same central differences along any
// direction of a stage's inputs (RichardsonAlong), and how far an exact derivative is from
// them (Compare).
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

// f: t -> an Eigen vector or matrix, the inputs moved by t along a direction: its derivative
// at t = 0 by central differences over h and h/2, extrapolated (error O(h^4)).
template <typename F>
auto RichardsonAlong(F f, double h) {
  using Value = decltype(f(0.0));
  const Value Dh = (f(h) - f(-h)) / (2 * h);
  const Value Dh2 = (f(h / 2) - f(-h / 2)) / h;
  return Value((4 * Dh2 - Dh) / 3);
}

// f: Design -> an Eigen vector or matrix.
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
    // -3 f0 + 4 f2 - f4 as differences from f0: an output the field leaves alone gets an
    // exact 0, not the rounding of 3 f0 over a step that can be 1e-7.
    const double h = 1e-4 * scale_at_zero;
    const Value f0 = at(0), f1 = at(h / 2), f2 = at(h), f4 = at(2 * h);
    const Value Dh = (4 * (f2 - f0) - (f4 - f0)) / (2 * h);
    const Value Dh2 = (4 * (f1 - f0) - (f2 - f0)) / h;
    return Value((4 * Dh2 - Dh) / 3);
  }
  // x + (-h) is x - h to the bit: the differences of RichardsonAlong are these.
  return RichardsonAlong([&](double t) { return at(x + t); }, 1e-3 * std::abs(x));
}

// An exact derivative against its reference, entry by entry, on two scales. `on_scale`: the
// largest |exact - reference| over the derivative's own scale (the largest entry of either).
// `on_entry`: over the entries of the reference above `significant` times that scale, the
// largest |exact - reference| relative to the entry itself, so that a wrong sign or a dropped
// term in a small entry cannot hide under the large ones; (row, col) is where it is.
struct Disagreement {
  double on_scale = 0, on_entry = 0;
  Eigen::Index row = 0, col = 0;
};
inline Disagreement Compare(const Eigen::Ref<const Eigen::MatrixXd>& exact,
                            const Eigen::Ref<const Eigen::MatrixXd>& reference,
                            double significant) {
  Disagreement e;
  const double scale = std::max(exact.cwiseAbs().maxCoeff(), reference.cwiseAbs().maxCoeff());
  if (scale == 0.0) return e;
  e.on_scale = (exact - reference).cwiseAbs().maxCoeff() / scale;
  for (Eigen::Index j = 0; j < exact.cols(); ++j) {
    for (Eigen::Index i = 0; i < exact.rows(); ++i) {
      const double r = std::abs(reference(i, j));
      if (r <= significant * scale) continue;
      const double relative = std::abs(exact(i, j) - reference(i, j)) / r;
      if (relative > e.on_entry) e = {e.on_scale, relative, i, j};
    }
  }
  return e;
}

}  // namespace halfcar::testing
