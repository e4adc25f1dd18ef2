#pragma once
// Physical parameters of the 4-dof half car (SI units throughout).
#include "model/bouc_wen.h"

namespace halfcar {

struct AxleParameters {
  double cg_distance = 1.0;        // [m] horizontal distance from body centre of gravity to axle
  double unsprung_mass = 40.0;     // [kg] wheel, tyre, brake and axle share
  double tyre_stiffness = 175500;  // [N/m]
  double damping = 1000;           // [N s/m] passive suspension damper
  double stiffness = 20000;        // [N/m] suspension spring k
  double alpha = 1.0;              // [-] elastic share: force = alpha k s + (1 - alpha) k z
  BoucWenParameters bouc_wen;      // hysteretic part of the spring
};

struct VehicleParameters {
  double sprung_mass = 730;     // [kg] body mass M
  double pitch_inertia = 1230;  // [kg m^2] body pitch inertia about the centre of gravity
  AxleParameters front;
  AxleParameters rear;

  double wheelbase() const { return front.cg_distance + rear.cg_distance; }
};

// Body mobility coefficients: body acceleration above front/rear axle per unit force at
// front/rear axle, y2'' = delta F_f + eta F_r, y4'' = eta F_f + zeta F_r.
struct BodyMobility {
  double delta;  // 1/M + a^2/I
  double eta;    // 1/M - a b/I
  double zeta;   // 1/M + b^2/I
};

inline BodyMobility ComputeBodyMobility(const VehicleParameters& v) {
  const double a = v.front.cg_distance, b = v.rear.cg_distance;
  const double M = v.sprung_mass, I = v.pitch_inertia;
  return {1.0 / M + a * a / I, 1.0 / M - a * b / I, 1.0 / M + b * b / I};
}

}  // namespace halfcar
