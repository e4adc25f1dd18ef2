#include "control/preview_lqr.h"

#include <sstream>

#include <Eigen/Eigenvalues>

#include "base/errors.h"

namespace halfcar {

Eigen::MatrixXd LqrStateWeight(const ControlParameters& c) {
  using namespace state;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(kSize, kSize);
  Q(kFrontTyreDeflection, kFrontTyreDeflection) = c.front.tyre_deflection;
  Q(kFrontStroke, kFrontStroke) = c.front.suspension_stroke;
  Q(kRearTyreDeflection, kRearTyreDeflection) = c.rear.tyre_deflection;
  Q(kRearStroke, kRearStroke) = c.rear.suspension_stroke;
  return Q;
}

Eigen::MatrixXd LqrControlWeight(const ControlParameters& c) {
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(2, 2);
  R(0, 0) = c.front.control_force;
  R(1, 1) = c.rear.control_force;
  return R;
}

PreviewLqrGains DesignPreviewLqr(const LinearHalfCar& model, const VehicleParameters& vehicle,
                                 const ControlParameters& control, double speed,
                                 const Eigen::MatrixXd* warm_S,
                                 const CareOptions& care_options,
                                 const ModalDecomposition* warm_closed_loop) {
  PreviewLqrGains g;
  const int n = state::kSize;
  g.rear_horizon = vehicle.wheelbase() / speed;
  if (control.law == ControlLaw::kPassive) {
    g.S = Eigen::MatrixXd::Zero(n, n);
    g.feedback = Eigen::MatrixXd::Zero(2, n);
    g.preview_input = Eigen::MatrixXd::Zero(2, n);
    g.N = Eigen::MatrixXd::Zero(n, n);
    g.Ac = model.A;
    return g;
  }
  g.active = true;
  g.front_horizon = control.preview_distance / speed;
  g.rear_horizon += g.front_horizon;
  g.rear_previewed = control.wheelbase_preview;
  const Eigen::MatrixXd Q = LqrStateWeight(control);
  const Eigen::MatrixXd R = LqrControlWeight(control);
  // Fast routes first, each falling back to the robust one (Newton–Kleinman with SLICOT
  // Lyapunov solves warm, the Schur method cold). A warm start too far for the chord is
  // solved cold by the eigenvector method before Newton–Kleinman: about 60 against 160 us at
  // n = 10, and independent of how far the start was.
  std::optional<CareSolution> fast;
  if (warm_S && warm_closed_loop) {
    fast = CareByChord(model.A, model.G, Q, R, *warm_S, *warm_closed_loop, care_options);
  }
  if (!fast && (!warm_S || warm_closed_loop)) {
    fast = CareByEigenvectors(model.A, model.G, Q, R, care_options);
  }
  if (fast) {
    g.care = std::move(*fast);
  } else {
    g.care = warm_S ? CareByNewtonKleinman(model.A, model.G, Q, R, *warm_S, care_options)
                    : CareBySchur(model.A, model.G, Q, R, care_options);
  }
  g.S = g.care.S;
  // R is diagonal and positive: R^-1 G' row by row.
  g.preview_input = model.G.transpose();
  g.preview_input.row(0) /= control.front.control_force;
  g.preview_input.row(1) /= control.rear.control_force;
  g.feedback = g.preview_input * g.S;
  g.N = model.G * g.preview_input;
  g.Ac = model.A - model.G * g.feedback;
  return g;
}

PreviewLqrTangent DifferentiatePreviewLqr(const LinearHalfCar& model,
                                          const LinearHalfCarTangent& dmodel,
                                          const VehicleParameters& vehicle,
                                          const VehicleParameters& dvehicle,
                                          const ControlParameters& control,
                                          const ControlParameters& dcontrol, double speed,
                                          double dspeed, const PreviewLqrGains& gains,
                                          const ModalDecomposition& closed_loop) {
  const int n = state::kSize;
  PreviewLqrTangent t;
  const double L = vehicle.wheelbase();
  const double dL = dvehicle.front.cg_distance + dvehicle.rear.cg_distance;
  // d(L / V) = dL / V - L dV / V^2.
  const double d_wheelbase_time = dL / speed - L * dspeed / (speed * speed);
  if (!gains.active) {
    t.dS = Eigen::MatrixXd::Zero(n, n);
    t.dfeedback = Eigen::MatrixXd::Zero(2, n);
    t.dpreview_input = Eigen::MatrixXd::Zero(2, n);
    t.dN = Eigen::MatrixXd::Zero(n, n);
    t.dAc = dmodel.dA;
    t.drear_horizon = d_wheelbase_time;
    return t;
  }
  const Eigen::MatrixXd dQ = LqrStateWeight(dcontrol);
  const Eigen::Vector2d rho(control.front.control_force, control.rear.control_force);
  const Eigen::Vector2d drho(dcontrol.front.control_force, dcontrol.rear.control_force);
  // P = R^-1 G' row by row (R diagonal): dP = R^-1 dG' - R^-1 dR R^-1 G'.
  t.dpreview_input = dmodel.dG.transpose();
  for (int i = 0; i < 2; ++i) {
    t.dpreview_input.row(i) =
        (t.dpreview_input.row(i) - drho(i) * gains.preview_input.row(i)) / rho(i);
  }
  // N = G P: dN = dG P + G dP.
  t.dN = dmodel.dG * gains.preview_input + model.G * t.dpreview_input;
  t.dS = CareSensitivity(closed_loop, gains.S, dmodel.dA, t.dN, dQ);
  t.dfeedback = t.dpreview_input * gains.S + gains.preview_input * t.dS;
  t.dAc = dmodel.dA - dmodel.dG * gains.feedback - model.G * t.dfeedback;
  t.dfront_horizon =
      dcontrol.preview_distance / speed - control.preview_distance * dspeed / (speed * speed);
  t.drear_horizon = t.dfront_horizon + d_wheelbase_time;
  return t;
}

}  // namespace halfcar
