#pragma once
// Controller choice and LQR weights of a design.
#include <string>

namespace halfcar {

enum class ControlLaw { kPassive, kPreviewLqr };

// LQR weights of one axle in J = integral of sum q_tyre (y - h)^2 + q_stroke s^2 + rho u^2.
struct AxleWeights {
  double tyre_deflection = 10;      // [1/m^2 in J's units] >= 0
  double suspension_stroke = 10;    // >= 0
  double control_force = 0.5e-8;    // [1/N^2] > 0
};

struct ControlParameters {
  ControlLaw law = ControlLaw::kPassive;
  double preview_distance = 0;   // [m] road seen ahead of the front tyre
  bool wheelbase_preview = true; // rear input known from the front one, (a+b)/V in advance
  AxleWeights front;
  AxleWeights rear;
};

std::string ToString(ControlLaw law);

}  // namespace halfcar
