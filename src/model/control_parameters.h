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

// Weights on the body's accelerations in J: q_heave a_heave^2 + q_pitch a_pitch^2, the heave
// at the centre of gravity [m/s^2] and the pitch [rad/s^2]. Since a = C x + D u, they add C'WC
// to Q, D'WD to R and the cross term C'WD (docs/method.md §3, "Weights on the body's
// accelerations"). Zero: the paper's cost.
struct BodyWeights {
  double heave_acceleration = 0;  // [s^4/m^2 in J's units] >= 0
  double pitch_acceleration = 0;  // [s^4/rad^2] >= 0

  bool any() const { return heave_acceleration != 0 || pitch_acceleration != 0; }
};

struct ControlParameters {
  ControlLaw law = ControlLaw::kPassive;
  double preview_distance = 0;   // [m] road seen ahead of the front tyre
  bool wheelbase_preview = true; // rear input known from the front one, (a+b)/V in advance
  AxleWeights front;
  AxleWeights rear;
  BodyWeights body;
};

std::string ToString(ControlLaw law);

}  // namespace halfcar
