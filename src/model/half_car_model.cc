#include "model/half_car_model.h"

#include <stdexcept>

#include "model/bouc_wen.h"
#include "numerics/dual.h"

namespace halfcar {

namespace {

// The mechanical parameters of one axle and of the body in a scalar type T: double for the
// model, Dual for its derivative along a change of the parameters (one formula for both).
template <typename T>
struct AxleT {
  T cg_distance, unsprung_mass, tyre_stiffness, damping, stiffness, alpha;
};
template <typename T>
struct VehicleT {
  T sprung_mass, pitch_inertia;
  AxleT<T> axle[2];  // front, rear
};

// A dense R x C array of Duals (Eigen matrices of a custom scalar would need its NumTraits).
template <int R, int C>
struct DualArray {
  Dual a[R][C];
  Dual& operator()(int r, int c) { return a[r][c]; }
};

// Linear part of the model shared by the equivalent-linear and nonlinear forms: rows 0-7.
// Suspension force on the body at one axle (up positive):
//   F = -[c s' + alpha k s + (1 - alpha) k z] + u,
// the wheel feels -F plus the tyre force -kt (y - h).
template <typename T, typename Square, typename Input>
void FillMechanicalRows(const VehicleT<T>& v, Square& A, Input& G, Input& D) {
  using namespace state;
  const T a = v.axle[0].cg_distance, b = v.axle[1].cg_distance;
  const T M = v.sprung_mass, I = v.pitch_inertia;
  // Body acceleration above axle j per unit force at axle i (delta, eta, zeta).
  const T one(1.0);
  const T delta = one / M + a * a / I, eta = one / M - a * b / I, zeta = one / M + b * b / I;
  const T mobility[2][2] = {{delta, eta}, {eta, zeta}};
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) A(r, c) = T(0.0);
    for (int c = 0; c < 2; ++c) G(r, c) = D(r, c) = T(0.0);
  }

  struct AxleIndices {
    int tyre, stroke, wheel_vel, body_vel, z;
  };
  const AxleIndices axles[2] = {
      {kFrontTyreDeflection, kFrontStroke, kFrontWheelVelocity, kFrontBodyVelocity,
       kFrontHysteretic},
      {kRearTyreDeflection, kRearStroke, kRearWheelVelocity, kRearBodyVelocity, kRearHysteretic}};

  for (int i = 0; i < 2; ++i) {
    const AxleIndices& ax = axles[i];
    const AxleT<T>& p = v.axle[i];
    const T m = p.unsprung_mass;
    // Kinematics.
    A(ax.tyre, ax.wheel_vel) = T(1.0);
    D(ax.tyre, i) = T(-1.0);
    A(ax.stroke, ax.body_vel) = T(1.0);
    A(ax.stroke, ax.wheel_vel) = T(-1.0);
    // Row vector of the passive suspension force magnitude P = c s' + alpha k s + (1-alpha) k z.
    T P[10];
    for (T& x : P) x = T(0.0);
    P[ax.body_vel] = p.damping;
    P[ax.wheel_vel] = -p.damping;
    P[ax.stroke] = p.alpha * p.stiffness;
    P[ax.z] = (one - p.alpha) * p.stiffness;
    // Wheel: m y'' = P - u - kt (y - h).
    for (int c = 0; c < 10; ++c) A(ax.wheel_vel, c) += P[c] / m;
    A(ax.wheel_vel, ax.tyre) -= p.tyre_stiffness / m;
    G(ax.wheel_vel, i) = -one / m;
    // Body above both axles: F = -P + u acting at axle i.
    for (int j = 0; j < 2; ++j) {
      const int body_row = axles[j].body_vel;
      for (int c = 0; c < 10; ++c) A(body_row, c) -= mobility[i][j] * P[c];
      G(body_row, i) = mobility[i][j];
    }
  }
}

AxleT<double> AxleOf(const AxleParameters& p) {
  return {p.cg_distance, p.unsprung_mass, p.tyre_stiffness, p.damping, p.stiffness, p.alpha};
}

VehicleT<double> VehicleOf(const VehicleParameters& v) {
  return {v.sprung_mass, v.pitch_inertia, {AxleOf(v.front), AxleOf(v.rear)}};
}

AxleT<Dual> AxleOf(const AxleParameters& p, const AxleParameters& dp) {
  return {{p.cg_distance, dp.cg_distance},       {p.unsprung_mass, dp.unsprung_mass},
          {p.tyre_stiffness, dp.tyre_stiffness}, {p.damping, dp.damping},
          {p.stiffness, dp.stiffness},           {p.alpha, dp.alpha}};
}

}  // namespace

LinearHalfCar BuildLinearHalfCar(const VehicleParameters& vehicle,
                                 const LinearizedHysteresis& front,
                                 const LinearizedHysteresis& rear) {
  using namespace state;
  LinearHalfCar m;
  FillMechanicalRows(VehicleOf(vehicle), m.A, m.G, m.D);
  // dz/dt = C s' + K z with s' = body velocity - wheel velocity.
  m.A(kFrontHysteretic, kFrontBodyVelocity) = front.C;
  m.A(kFrontHysteretic, kFrontWheelVelocity) = -front.C;
  m.A(kFrontHysteretic, kFrontHysteretic) = front.K;
  m.A(kRearHysteretic, kRearBodyVelocity) = rear.C;
  m.A(kRearHysteretic, kRearWheelVelocity) = -rear.C;
  m.A(kRearHysteretic, kRearHysteretic) = rear.K;
  return m;
}

LinearHalfCarTangent BuildLinearHalfCarTangent(const VehicleParameters& vehicle,
                                               const VehicleParameters& dvehicle,
                                               const LinearizedHysteresis& dfront,
                                               const LinearizedHysteresis& drear) {
  using namespace state;
  const VehicleT<Dual> v{{vehicle.sprung_mass, dvehicle.sprung_mass},
                         {vehicle.pitch_inertia, dvehicle.pitch_inertia},
                         {AxleOf(vehicle.front, dvehicle.front), AxleOf(vehicle.rear, dvehicle.rear)}};
  DualArray<10, 10> A;
  DualArray<10, 2> G, D;
  FillMechanicalRows(v, A, G, D);
  LinearHalfCarTangent t;
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) t.dA(r, c) = A(r, c).d;
    for (int c = 0; c < 2; ++c) t.dG(r, c) = G(r, c).d;
  }
  // The hysteretic rows dz/dt = C s' + K z (FillMechanicalRows leaves them zero).
  t.dA(kFrontHysteretic, kFrontBodyVelocity) = dfront.C;
  t.dA(kFrontHysteretic, kFrontWheelVelocity) = -dfront.C;
  t.dA(kFrontHysteretic, kFrontHysteretic) = dfront.K;
  t.dA(kRearHysteretic, kRearBodyVelocity) = drear.C;
  t.dA(kRearHysteretic, kRearWheelVelocity) = -drear.C;
  t.dA(kRearHysteretic, kRearHysteretic) = drear.K;
  return t;
}

NonlinearHalfCar::NonlinearHalfCar(const VehicleParameters& vehicle) : vehicle_(vehicle) {
  FillMechanicalRows(VehicleOf(vehicle_), A_, G_, D_);
  // Rate's pattern; any other nonzero of the mechanical rows would be dropped silently.
  StateMatrix pattern = StateMatrix::Zero();
  InputMatrix g_pattern = InputMatrix::Zero(), d_pattern = InputMatrix::Zero();
  for (int i = 0; i < 2; ++i) {
    const AxleStates& a = kAxleStates[i];
    pattern(a.tyre, a.wheel_vel) = pattern(a.stroke, a.body_vel) = pattern(a.stroke, a.wheel_vel) = 1;
    d_pattern(a.tyre, i) = 1;
    const int wheel_columns[5] = {a.tyre, a.stroke, a.wheel_vel, a.body_vel, a.z};
    for (int k = 0; k < 5; ++k) {
      pattern(a.wheel_vel, wheel_columns[k]) = 1;
      terms_[i].wheel[k] = A_(a.wheel_vel, wheel_columns[k]);
    }
    g_pattern(a.wheel_vel, i) = 1;
    terms_[i].wheel[5] = G_(a.wheel_vel, i);
    const int body_columns[4] = {a.stroke, a.wheel_vel, a.body_vel, a.z};
    for (int j = 0; j < 2; ++j) {
      const int row = kAxleStates[j].body_vel;
      for (int k = 0; k < 4; ++k) {
        pattern(row, body_columns[k]) = 1;
        terms_[i].body[j][k] = A_(row, body_columns[k]);
      }
      g_pattern(row, i) = 1;
      terms_[i].body[j][4] = G_(row, i);
    }
  }
  bool covered = ((A_.array() != 0.0) && (pattern.array() == 0.0)).count() == 0 &&
                 ((G_.array() != 0.0) && (g_pattern.array() == 0.0)).count() == 0 &&
                 ((D_.array() != 0.0) && (d_pattern.array() == 0.0)).count() == 0;
  for (int i = 0; i < 2; ++i) {  // the kinematic rows Rate writes with unit coefficients
    const AxleStates& a = kAxleStates[i];
    covered = covered && A_(a.tyre, a.wheel_vel) == 1.0 && D_(a.tyre, i) == -1.0 &&
              A_(a.stroke, a.body_vel) == 1.0 && A_(a.stroke, a.wheel_vel) == -1.0;
  }
  if (!covered) throw std::logic_error("NonlinearHalfCar: mechanical rows outside Rate's pattern");
}

StateVector NonlinearHalfCar::Rate(const StateVector& x, const Eigen::Vector2d& u,
                                   const Eigen::Vector2d& road_velocity) const {
  StateVector dx;
  Rate(x.data(), u.data(), road_velocity.data(), dx.data());
  return dx;
}

Eigen::Vector2d BodyAccelerations(const VehicleParameters& vehicle, double front_body_acc,
                                  double rear_body_acc) {
  return {HeaveFromAxles(vehicle, front_body_acc, rear_body_acc),
          PitchFromAxles(vehicle, front_body_acc, rear_body_acc)};
}

Eigen::RowVectorXd HeaveFromAxlesTangent(const VehicleParameters& vehicle,
                                         const VehicleParameters& dvehicle,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& f,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& r,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& df,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& dr) {
  // heave = (b f + a r) / L, L = a + b.
  const double a = vehicle.front.cg_distance, b = vehicle.rear.cg_distance, L = a + b;
  const double da = dvehicle.front.cg_distance, db = dvehicle.rear.cg_distance, dL = da + db;
  return (db * f + b * df + da * r + a * dr) / L - (b * f + a * r) * (dL / (L * L));
}

Eigen::RowVectorXd PitchFromAxlesTangent(const VehicleParameters& vehicle,
                                         const VehicleParameters& dvehicle,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& f,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& r,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& df,
                                         const Eigen::Ref<const Eigen::RowVectorXd>& dr) {
  // pitch = (f - r) / L.
  const double L = vehicle.wheelbase();
  const double dL = dvehicle.front.cg_distance + dvehicle.rear.cg_distance;
  return (df - dr) / L - (f - r) * (dL / (L * L));
}

}  // namespace halfcar
