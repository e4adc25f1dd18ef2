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

#include "model/bouc_wen.h"
#include "model/vehicle.h"
#include "numerics/lanes.h"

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
  // The same on arrays: x and dx of state::kSize, u and road_velocity of 2; T = double, or
  // Lanes for four simulations at once (the same bits as four doubles).
  template <typename T>
  HALFCAR_LANES_INLINE void Rate(const T* x, const T* u, const T* road_velocity, T* dx) const;

  const VehicleParameters& vehicle() const { return vehicle_; }
  // Rows 0-7 of the system matrix; rows 8-9 are zero.
  const StateMatrix& mechanical_matrix() const { return A_; }
  const InputMatrix& control_matrix() const { return G_; }
  const InputMatrix& road_matrix() const { return D_; }

 private:
  struct AxleStates {
    int tyre, stroke, wheel_vel, body_vel, z;
  };
  static constexpr AxleStates kAxleStates[2] = {
      {state::kFrontTyreDeflection, state::kFrontStroke, state::kFrontWheelVelocity,
       state::kFrontBodyVelocity, state::kFrontHysteretic},
      {state::kRearTyreDeflection, state::kRearStroke, state::kRearWheelVelocity,
       state::kRearBodyVelocity, state::kRearHysteretic}};

  VehicleParameters vehicle_;
  StateMatrix A_;
  InputMatrix G_, D_;
  // Per axle i the nonzero coefficients of its wheel row and of both body rows of A_ and G_,
  // in the order Rate uses them (the mechanical rows' pattern, checked when built): Rate runs
  // 4 times per time step of a simulation, where a dense 10 x 10 product would be 40 % of it.
  struct AxleTerms {
    double wheel[6];       // wheel-velocity row: tyre, stroke, wheel v, body v, z, u
    double body[2][5];     // body-velocity row of axle j: stroke, wheel v, body v, z, u of axle i
  };
  AxleTerms terms_[2] = {};
};

template <typename T>
HALFCAR_LANES_INLINE void NonlinearHalfCar::Rate(const T* x, const T* u, const T* road_velocity,
                                                 T* dx) const {
  // The mechanical rows written out over their nonzeros (FillMechanicalRows: tyre' = y' - h',
  // stroke' = body v - wheel v; wheel and body accelerations from the suspension forces).
  // Sums as balanced trees (TreeSum): the simulation's speed is bound by these chains.
  T body[2][10];  // body row j: the five terms of each axle
  for (int i = 0; i < 2; ++i) {
    const AxleStates& a = kAxleStates[i];
    const AxleTerms& t = terms_[i];
    dx[a.tyre] = x[a.wheel_vel] - road_velocity[i];
    dx[a.stroke] = x[a.body_vel] - x[a.wheel_vel];
    const T wheel[6] = {t.wheel[0] * x[a.tyre],     t.wheel[1] * x[a.stroke],
                        t.wheel[2] * x[a.wheel_vel], t.wheel[3] * x[a.body_vel],
                        t.wheel[4] * x[a.z],         t.wheel[5] * u[i]};
    dx[a.wheel_vel] = TreeSum(wheel);
    for (int j = 0; j < 2; ++j) {
      const T from[5] = {x[a.stroke], x[a.wheel_vel], x[a.body_vel], x[a.z], u[i]};
      for (int k = 0; k < 5; ++k) body[j][5 * i + k] = t.body[j][k] * from[k];
    }
  }
  dx[state::kFrontBodyVelocity] = TreeSum(body[0]);
  dx[state::kRearBodyVelocity] = TreeSum(body[1]);
  dx[state::kFrontHysteretic] =
      BoucWenRate(vehicle_.front.bouc_wen, x[state::kFrontHysteretic],
                  T(x[state::kFrontBodyVelocity] - x[state::kFrontWheelVelocity]));
  dx[state::kRearHysteretic] =
      BoucWenRate(vehicle_.rear.bouc_wen, x[state::kRearHysteretic],
                  T(x[state::kRearBodyVelocity] - x[state::kRearWheelVelocity]));
}

// Heave at the centre of gravity and pitch (positive nose up) from the body motion above the
// front and rear axles (y2 = yc + a theta, y4 = yc - b theta). One definition for numbers
// (the simulation's accelerations) and for rows of the closed-loop matrices (the linear
// model's output map), so both compute bit for bit the same.
template <typename T>
HALFCAR_LANES_INLINE auto HeaveFromAxles(const VehicleParameters& vehicle, const T& front, const T& rear) {
  const double a = vehicle.front.cg_distance, b = vehicle.rear.cg_distance;
  return (b * front + a * rear) / (a + b);
}
template <typename T>
HALFCAR_LANES_INLINE auto PitchFromAxles(const VehicleParameters& vehicle, const T& front, const T& rear) {
  return (front - rear) / vehicle.wheelbase();
}

// The change of a heave or pitch row (HeaveFromAxles, PitchFromAxles of the rows f and r)
// along a change (df, dr) of the rows and `dvehicle` of the cg distances.
Eigen::RowVectorXd HeaveFromAxlesTangent(const VehicleParameters& vehicle,
                                         const VehicleParameters& dvehicle,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& f,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& r,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& df,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& dr);
Eigen::RowVectorXd PitchFromAxlesTangent(const VehicleParameters& vehicle,
                                         const VehicleParameters& dvehicle,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& f,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& r,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& df,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& dr);

// Body accelerations from the state derivative: heave at the centre of gravity [m/s^2]
// and pitch [rad/s^2].
Eigen::Vector2d BodyAccelerations(const VehicleParameters& vehicle, double front_body_acc,
                                  double rear_body_acc);

}  // namespace halfcar
