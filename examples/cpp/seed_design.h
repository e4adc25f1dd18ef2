// The paper's example vehicle at 20 m/s on a road of roughness 1e-5 m with 2 m of preview
// (studies/seed_vehicle.json), written as the plain structs of model/design.h.
#pragma once

#include "model/design.h"

inline halfcar::Design SeedDesign() {
  using namespace halfcar;
  auto axle = [](double cg_distance, double unsprung_mass, double damping, double stiffness) {
    AxleParameters a;
    a.cg_distance = cg_distance;        // m from the body's centre of gravity
    a.unsprung_mass = unsprung_mass;    // kg
    a.tyre_stiffness = 175500;          // N/m
    a.damping = damping;                // N s/m
    a.stiffness = stiffness;            // N/m
    a.alpha = 0.2;                      // elastic share of the spring
    a.bouc_wen = {1.5, 0.5, 0.5, 1.0};  // A, beta, gamma, n
    return a;
  };
  Design d;
  d.vehicle.sprung_mass = 730;     // kg
  d.vehicle.pitch_inertia = 1230;  // kg m^2
  d.vehicle.front = axle(1.011, 40, 1290, 19960);
  d.vehicle.rear = axle(1.803, 35.5, 1620, 17500);
  d.road.roughness = 1e-5;  // m
  d.road.speed = 20;        // m/s
  d.control.law = ControlLaw::kPreviewLqr;
  d.control.preview_distance = 2.0;  // m
  d.control.front = {10, 10, 0.5e-8};  // weights: tyre deflection, stroke, control force
  d.control.rear = {10, 10, 0.5e-8};
  return d;
}
