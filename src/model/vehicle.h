#pragma once
// Physical parameters of the 4-dof half car (SI units throughout).
#include <optional>
#include <string>
#include <vector>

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
  // [m] suspension travel from static to the bump stop, the same both ways; absent: no bump
  // stop is modelled and no working-space statistics are reported.
  std::optional<double> rattle_space;
};

// A point of the body where the ride is assessed (a seat, say).
struct BodyPoint {
  std::string name;
  double x = 0;  // [m] longitudinal position from the centre of gravity, positive forward
};

struct VehicleParameters {
  double sprung_mass = 730;     // [kg] body mass M
  double pitch_inertia = 1230;  // [kg m^2] body pitch inertia about the centre of gravity
  AxleParameters front;
  AxleParameters rear;
  std::vector<BodyPoint> points;  // where comfort is reported besides the centre of gravity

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

// Standard gravity [m/s^2] (the static loads use it).
inline constexpr double kStandardGravity = 9.80665;

// Static vertical tyre load of the front and rear axle [N]: the body's share by the lever
// rule plus the unsprung mass.
inline double FrontStaticLoad(const VehicleParameters& v) {
  return (v.sprung_mass * v.rear.cg_distance / v.wheelbase() + v.front.unsprung_mass) *
         kStandardGravity;
}
inline double RearStaticLoad(const VehicleParameters& v) {
  return (v.sprung_mass * v.front.cg_distance / v.wheelbase() + v.rear.unsprung_mass) *
         kStandardGravity;
}

}  // namespace halfcar
