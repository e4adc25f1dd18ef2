// Evaluates the paper's seed vehicle through the installed solver library and checks the
// front tyre-deflection rms against the whole-chain reference figure (docs/method.md).
#include <cmath>
#include <cstdio>

#include "solver/statistical_linearization.h"

int main() {
  using namespace halfcar;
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
  d.road.roughness = 1e-5;
  d.road.speed = 20;
  d.control.law = ControlLaw::kPreviewLqr;
  d.control.preview_distance = 2.0;
  d.control.front = {10, 10, 0.5e-8};
  d.control.rear = {10, 10, 0.5e-8};
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  const double tyre = s.response.front.tyre_deflection;
  std::printf("front tyre deflection rms %.6g m after %d iterations\n", tyre, s.iterations);
  return std::abs(tyre - 4.2210e-3) <= 0.5e-7 ? 0 : 1;
}
