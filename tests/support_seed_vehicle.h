#pragma once
// The paper's example vehicle (section 4), shared by tests.
#include "study/design_spec.h"

namespace halfcar::testing {

inline Design SeedDesign() {
  Design d;
  auto axle = [](double cg, double mu, double c, double k) {
    AxleParameters a;
    a.cg_distance = cg;
    a.unsprung_mass = mu;
    a.tyre_stiffness = 175500;
    a.damping = c;
    a.stiffness = k;
    a.alpha = 0.2;
    a.bouc_wen = {1.5, 0.5, 0.5, 1.0};
    return a;
  };
  d.vehicle.sprung_mass = 730;
  d.vehicle.pitch_inertia = 1230;
  d.vehicle.front = axle(1.011, 40, 1290, 19960);
  d.vehicle.rear = axle(1.803, 35.5, 1620, 17500);
  d.road = {1e-5, 20};
  d.control.law = ControlLaw::kPreviewLqr;
  d.control.preview_distance = 2.0;
  d.control.wheelbase_preview = true;
  d.control.front = {10, 10, 0.5e-8};
  d.control.rear = {10, 10, 0.5e-8};
  return d;
}

}  // namespace halfcar::testing
