#include "model/half_car_model.h"

#include "model/bouc_wen.h"

namespace halfcar {

namespace {

// Linear part of the model shared by the equivalent-linear and nonlinear forms: rows 0-7.
// Suspension force on the body at one axle (up positive):
//   F = -[c s' + alpha k s + (1 - alpha) k z] + u,
// the wheel feels -F plus the tyre force -kt (y - h).
void FillMechanicalRows(const VehicleParameters& v, StateMatrix& A, InputMatrix& G,
                        InputMatrix& D) {
  using namespace state;
  const BodyMobility mob = ComputeBodyMobility(v);
  A.setZero();
  G.setZero();
  D.setZero();

  struct AxleIndices {
    int tyre, stroke, wheel_vel, body_vel, z;
  };
  const AxleIndices axles[2] = {
      {kFrontTyreDeflection, kFrontStroke, kFrontWheelVelocity, kFrontBodyVelocity,
       kFrontHysteretic},
      {kRearTyreDeflection, kRearStroke, kRearWheelVelocity, kRearBodyVelocity, kRearHysteretic}};
  const AxleParameters* params[2] = {&v.front, &v.rear};
  // Body acceleration above axle j per unit force at axle i.
  const double mobility[2][2] = {{mob.delta, mob.eta}, {mob.eta, mob.zeta}};

  for (int i = 0; i < 2; ++i) {
    const AxleIndices& ax = axles[i];
    const AxleParameters& p = *params[i];
    const double m = p.unsprung_mass;
    // Kinematics.
    A(ax.tyre, ax.wheel_vel) = 1.0;
    D(ax.tyre, i) = -1.0;
    A(ax.stroke, ax.body_vel) = 1.0;
    A(ax.stroke, ax.wheel_vel) = -1.0;
    // Row vector of the passive suspension force magnitude P = c s' + alpha k s + (1-alpha) k z.
    Eigen::Matrix<double, 1, 10> P = Eigen::Matrix<double, 1, 10>::Zero();
    P(ax.body_vel) = p.damping;
    P(ax.wheel_vel) = -p.damping;
    P(ax.stroke) = p.alpha * p.stiffness;
    P(ax.z) = (1.0 - p.alpha) * p.stiffness;
    // Wheel: m y'' = P - u - kt (y - h).
    A.row(ax.wheel_vel) += P / m;
    A(ax.wheel_vel, ax.tyre) -= p.tyre_stiffness / m;
    G(ax.wheel_vel, i) = -1.0 / m;
    // Body above both axles: F = -P + u acting at axle i.
    for (int j = 0; j < 2; ++j) {
      const int body_row = axles[j].body_vel;
      A.row(body_row) -= mobility[i][j] * P;
      G(body_row, i) = mobility[i][j];
    }
  }
}

}  // namespace

LinearHalfCar BuildLinearHalfCar(const VehicleParameters& vehicle,
                                 const LinearizedHysteresis& front,
                                 const LinearizedHysteresis& rear) {
  using namespace state;
  LinearHalfCar m;
  FillMechanicalRows(vehicle, m.A, m.G, m.D);
  // dz/dt = C s' + K z with s' = body velocity - wheel velocity.
  m.A(kFrontHysteretic, kFrontBodyVelocity) = front.C;
  m.A(kFrontHysteretic, kFrontWheelVelocity) = -front.C;
  m.A(kFrontHysteretic, kFrontHysteretic) = front.K;
  m.A(kRearHysteretic, kRearBodyVelocity) = rear.C;
  m.A(kRearHysteretic, kRearWheelVelocity) = -rear.C;
  m.A(kRearHysteretic, kRearHysteretic) = rear.K;
  return m;
}

NonlinearHalfCar::NonlinearHalfCar(const VehicleParameters& vehicle) : vehicle_(vehicle) {
  FillMechanicalRows(vehicle_, A_, G_, D_);
}

StateVector NonlinearHalfCar::Rate(const StateVector& x, const Eigen::Vector2d& u,
                                   const Eigen::Vector2d& road_velocity) const {
  using namespace state;
  StateVector dx = A_ * x + G_ * u + D_ * road_velocity;
  dx(kFrontHysteretic) = BoucWenRate(vehicle_.front.bouc_wen, x(kFrontHysteretic),
                                     x(kFrontBodyVelocity) - x(kFrontWheelVelocity));
  dx(kRearHysteretic) = BoucWenRate(vehicle_.rear.bouc_wen, x(kRearHysteretic),
                                    x(kRearBodyVelocity) - x(kRearWheelVelocity));
  return dx;
}

Eigen::Vector2d BodyAccelerations(const VehicleParameters& vehicle, double front_body_acc,
                                  double rear_body_acc) {
  return {HeaveFromAxles(vehicle, front_body_acc, rear_body_acc),
          PitchFromAxles(vehicle, front_body_acc, rear_body_acc)};
}

}  // namespace halfcar
