#pragma once
// State-space model of the half car with hysteretic suspension springs (docs/method.md §1).
//
// State x (10), the paper's ordering:
//   0 front tyre deflection  y1 - hf      5 rear suspension stroke  y4 - y3
//   1 front suspension stroke y2 - y1     6 rear wheel velocity     y3'
//   2 front wheel velocity    y1'         7 rear body velocity      y4'
//   3 front body velocity     y2'         8 front hysteretic displacement z_f
//   4 rear tyre deflection    y3 - hr     9 rear hysteretic displacement  z_r
// y1, y3: wheel heights; y2, y4: body heights above the front/rear axle; stroke = body - wheel.
// Control u = [u_f, u_r] [N] pushes the body up and the wheel down at each axle.
// Road input w' = [hf', hr'] [m/s] enters only the tyre-deflection rows, with coefficient -1.
#include <Eigen/Core>

#include "model/vehicle.h"

namespace halfcar {

namespace state {
inline constexpr int kFrontTyreDeflection = 0;
inline constexpr int kFrontStroke = 1;
inline constexpr int kFrontWheelVelocity = 2;
inline constexpr int kFrontBodyVelocity = 3;
inline constexpr int kRearTyreDeflection = 4;
inline constexpr int kRearStroke = 5;
inline constexpr int kRearWheelVelocity = 6;
inline constexpr int kRearBodyVelocity = 7;
inline constexpr int kFrontHysteretic = 8;
inline constexpr int kRearHysteretic = 9;
inline constexpr int kSize = 10;
}  // namespace state

using StateMatrix = Eigen::Matrix<double, 10, 10>;
using StateVector = Eigen::Matrix<double, 10, 1>;
using InputMatrix = Eigen::Matrix<double, 10, 2>;

// Equivalent linear Bouc–Wen law of one axle: dz/dt = C v + K z.
struct LinearizedHysteresis {
  double C = 1.0;   // [-] equivalent damping coefficient E[d(dz/dt)/dv]
  double K = -0.1;  // [1/s] equivalent stiffness E[d(dz/dt)/dz]; must be < 0 for stability
};

struct LinearHalfCar {
  StateMatrix A;  // system matrix
  InputMatrix G;  // control input matrix (u_f, u_r)
  InputMatrix D;  // road velocity input matrix (hf', hr')
};

// Equivalent linear model: the Bouc–Wen rows replaced by dz/dt = C v + K z.
LinearHalfCar BuildLinearHalfCar(const VehicleParameters& vehicle,
                                 const LinearizedHysteresis& front,
                                 const LinearizedHysteresis& rear);

// d(A, G) along a change of the parameters: `dvehicle` holds the derivative of every field
// of `vehicle` along the direction (zero for those that do not change), dfront / drear those
// of the equivalent coefficients. D does not depend on the parameters.
struct LinearHalfCarTangent {
  StateMatrix dA = StateMatrix::Zero();
  InputMatrix dG = InputMatrix::Zero();
};
LinearHalfCarTangent BuildLinearHalfCarTangent(const VehicleParameters& vehicle,
                                               const VehicleParameters& dvehicle,
                                               const LinearizedHysteresis& dfront,
                                               const LinearizedHysteresis& drear);

// The full nonlinear model (Bouc–Wen law for z), for time integration. The mechanical rows
// are linear and built once; only the two hysteretic rows are evaluated pointwise.
class NonlinearHalfCar {
 public:
  explicit NonlinearHalfCar(const VehicleParameters& vehicle);

  // dx/dt for control u [N] and road velocity [hf', hr'] [m/s].
  StateVector Rate(const StateVector& x, const Eigen::Vector2d& u,
                   const Eigen::Vector2d& road_velocity) const;

  const VehicleParameters& vehicle() const { return vehicle_; }
  // Rows 0-7 of the system matrix; rows 8-9 are zero.
  const StateMatrix& mechanical_matrix() const { return A_; }
  const InputMatrix& control_matrix() const { return G_; }
  const InputMatrix& road_matrix() const { return D_; }

 private:
  VehicleParameters vehicle_;
  StateMatrix A_;
  InputMatrix G_, D_;
  // Per axle i the nonzero coefficients of its wheel row and of both body rows of A_ and G_,
  // in the order Rate uses them (the mechanical rows' pattern, checked when built): Rate runs
  // 4 times per time step of a simulation, where the dense 10 x 10 product was 40 % of it.
  struct AxleTerms {
    double wheel[6];       // wheel-velocity row: tyre, stroke, wheel v, body v, z, u
    double body[2][5];     // body-velocity row of axle j: stroke, wheel v, body v, z, u of axle i
  };
  AxleTerms terms_[2] = {};
};

// Heave at the centre of gravity and pitch (positive nose up) from the body motion above the
// front and rear axles (y2 = yc + a theta, y4 = yc - b theta). One definition for numbers
// (the simulation's accelerations) and for rows of the closed-loop matrices (the linear
// model's output map), so both compute bit for bit the same.
template <typename T>
auto HeaveFromAxles(const VehicleParameters& vehicle, const T& front, const T& rear) {
  const double a = vehicle.front.cg_distance, b = vehicle.rear.cg_distance;
  return (b * front + a * rear) / (a + b);
}
template <typename T>
auto PitchFromAxles(const VehicleParameters& vehicle, const T& front, const T& rear) {
  return (front - rear) / vehicle.wheelbase();
}

// Body accelerations from the state derivative: heave at the centre of gravity [m/s^2]
// and pitch [rad/s^2].
Eigen::Vector2d BodyAccelerations(const VehicleParameters& vehicle, double front_body_acc,
                                  double rear_body_acc);

}  // namespace halfcar
