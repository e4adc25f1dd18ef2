#include "control/preview_lqr.h"

#include <sstream>

#include <Eigen/Cholesky>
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

BodyAccelerationMap BodyAccelerationRows(const LinearHalfCar& model,
                                         const VehicleParameters& vehicle) {
  using namespace state;
  BodyAccelerationMap m;
  m.C.row(0) = HeaveFromAxles(vehicle, model.A.row(kFrontBodyVelocity), model.A.row(kRearBodyVelocity));
  m.C.row(1) = PitchFromAxles(vehicle, model.A.row(kFrontBodyVelocity), model.A.row(kRearBodyVelocity));
  m.D.row(0) = HeaveFromAxles(vehicle, model.G.row(kFrontBodyVelocity), model.G.row(kRearBodyVelocity));
  m.D.row(1) = PitchFromAxles(vehicle, model.G.row(kFrontBodyVelocity), model.G.row(kRearBodyVelocity));
  return m;
}

LqrCost LqrCostWeights(const LinearHalfCar& model, const VehicleParameters& vehicle,
                       const ControlParameters& control) {
  LqrCost c{LqrStateWeight(control), LqrControlWeight(control),
            Eigen::MatrixXd::Zero(state::kSize, 2)};
  if (!control.body.any()) return c;
  const BodyAccelerationMap a = BodyAccelerationRows(model, vehicle);
  const Eigen::Vector2d w(control.body.heave_acceleration, control.body.pitch_acceleration);
  const Eigen::Matrix<double, 2, 10> WC = w.asDiagonal() * a.C;
  c.Q += a.C.transpose() * WC;
  c.R += a.D.transpose() * w.asDiagonal() * a.D;
  c.M = WC.transpose() * a.D;
  // Symmetric to the last bit, as the Riccati solvers expect of their data.
  c.Q = 0.5 * (c.Q + c.Q.transpose()).eval();
  c.R = 0.5 * (c.R + c.R.transpose()).eval();
  return c;
}

namespace {

// d(Ca, Da) along (dA, dG) and the cg distances' change.
BodyAccelerationMap BodyAccelerationRowsTangent(const LinearHalfCar& model,
                                                const LinearHalfCarTangent& dmodel,
                                                const VehicleParameters& vehicle,
                                                const VehicleParameters& dvehicle) {
  using namespace state;
  BodyAccelerationMap d;
  const auto rows = [&](const auto& X, const auto& dX, auto& out) {
    const Eigen::RowVectorXd f = X.row(kFrontBodyVelocity), r = X.row(kRearBodyVelocity);
    const Eigen::RowVectorXd df = dX.row(kFrontBodyVelocity), dr = dX.row(kRearBodyVelocity);
    out.row(0) = HeaveFromAxlesTangent(vehicle, dvehicle, f, r, df, dr);
    out.row(1) = PitchFromAxlesTangent(vehicle, dvehicle, f, r, df, dr);
  };
  rows(model.A, dmodel.dA, d.C);
  rows(model.G, dmodel.dG, d.D);
  return d;
}

// The CARE's stabilizing solution of (A, G, Q, R): fast routes first, each falling back to the
// robust one (Newton–Kleinman with SLICOT Lyapunov solves warm, the Schur method cold). A warm
// start too far for the chord is solved cold by the eigenvector method before Newton–Kleinman:
// about 60 against 160 us at n = 10, and independent of how far the start was.
CareSolution SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                       const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                       const Eigen::MatrixXd* warm_S, const CareOptions& care_options,
                       const ModalDecomposition* warm_closed_loop) {
  std::optional<CareSolution> fast;
  if (warm_S && warm_closed_loop) {
    fast = CareByChord(A, G, Q, R, *warm_S, *warm_closed_loop, care_options);
  }
  if (!fast && (!warm_S || warm_closed_loop)) {
    fast = CareByEigenvectors(A, G, Q, R, care_options);
  }
  if (fast) return std::move(*fast);
  return warm_S ? CareByNewtonKleinman(A, G, Q, R, *warm_S, care_options)
                : CareBySchur(A, G, Q, R, care_options);
}

}  // namespace

PreviewLqrGains DesignPreviewLqr(const LinearHalfCar& model, const VehicleParameters& vehicle,
                                 const ControlParameters& control, double speed,
                                 const Eigen::MatrixXd* warm_S,
                                 const CareOptions& care_options,
                                 const ModalDecomposition* warm_closed_loop) {
  PreviewLqrGains g;
  const int n = state::kSize;
  g.rear_horizon = vehicle.wheelbase() / speed;
  g.cross_feedback = Eigen::MatrixXd::Zero(2, n);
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
  if (!control.body.any()) {
    // The paper's cost: R diagonal and positive, R^-1 G' row by row.
    g.care = SolveCare(model.A, model.G, LqrStateWeight(control), LqrControlWeight(control),
                       warm_S, care_options, warm_closed_loop);
    g.S = g.care.S;
    g.preview_input = model.G.transpose();
    g.preview_input.row(0) /= control.front.control_force;
    g.preview_input.row(1) /= control.rear.control_force;
    g.feedback = g.preview_input * g.S;
  } else {
    // The cross term folded into the standard CARE: u = v - R^-1 M' x leaves the cost
    // x'(Q - M R^-1 M')x + v'Rv on x' = (A - G R^-1 M') x + G v. Every route solves that one, and
    // its closed loop A - G R^-1 M' - N S is this controller's A - G K.
    const LqrCost cost = LqrCostWeights(model, vehicle, control);
    const Eigen::LLT<Eigen::Matrix2d> R(cost.R);
    g.cross_feedback = R.solve(cost.M.transpose());
    const Eigen::MatrixXd A = model.A - model.G * g.cross_feedback;
    Eigen::MatrixXd Q = cost.Q - cost.M * g.cross_feedback;
    Q = 0.5 * (Q + Q.transpose()).eval();
    g.care = SolveCare(A, model.G, Q, cost.R, warm_S, care_options, warm_closed_loop);
    g.S = g.care.S;
    g.preview_input = R.solve(model.G.transpose());
    g.feedback = g.preview_input * g.S + g.cross_feedback;
  }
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
  if (!control.body.any() && !dcontrol.body.any()) {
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
  } else {
    // The cost's change: Q = Q0 + C'WC, R = R0 + D'WD, M = C'WD with a = C x + D u.
    const BodyAccelerationMap a = BodyAccelerationRows(model, vehicle);
    const BodyAccelerationMap da = BodyAccelerationRowsTangent(model, dmodel, vehicle, dvehicle);
    const Eigen::Matrix2d W =
        Eigen::Vector2d(control.body.heave_acceleration, control.body.pitch_acceleration).asDiagonal();
    const Eigen::Matrix2d dW =
        Eigen::Vector2d(dcontrol.body.heave_acceleration, dcontrol.body.pitch_acceleration).asDiagonal();
    const Eigen::MatrixXd CtW = a.C.transpose() * W;
    Eigen::MatrixXd dQ = LqrStateWeight(dcontrol) + da.C.transpose() * W * a.C +
                         a.C.transpose() * dW * a.C + CtW * da.C;
    dQ = 0.5 * (dQ + dQ.transpose()).eval();
    Eigen::Matrix2d dR = LqrControlWeight(dcontrol) + da.D.transpose() * W * a.D +
                         a.D.transpose() * dW * a.D + a.D.transpose() * W * da.D;
    dR = 0.5 * (dR + dR.transpose()).eval();
    const Eigen::MatrixXd M = CtW * a.D;
    const Eigen::MatrixXd dM = da.C.transpose() * W * a.D + a.C.transpose() * dW * a.D + CtW * da.D;
    const Eigen::LLT<Eigen::Matrix2d> R(LqrCostWeights(model, vehicle, control).R);
    // X = R^-1 Y: dX = R^-1 (dY - dR X), for the preview input R^-1 G' and the cross feedback
    // R^-1 M'.
    t.dpreview_input = R.solve(dmodel.dG.transpose() - dR * gains.preview_input);
    const Eigen::MatrixXd dcross = R.solve(dM.transpose() - dR * gains.cross_feedback);
    t.dN = dmodel.dG * gains.preview_input + model.G * t.dpreview_input;
    // The standard CARE's data A - G R^-1 M' and Q - M R^-1 M' (see DesignPreviewLqr).
    const Eigen::MatrixXd dA = dmodel.dA - dmodel.dG * gains.cross_feedback - model.G * dcross;
    Eigen::MatrixXd dQs = dQ - dM * gains.cross_feedback - M * dcross;
    dQs = 0.5 * (dQs + dQs.transpose()).eval();
    t.dS = CareSensitivity(closed_loop, gains.S, dA, t.dN, dQs);
    t.dfeedback = t.dpreview_input * gains.S + gains.preview_input * t.dS + dcross;
  }
  t.dAc = dmodel.dA - dmodel.dG * gains.feedback - model.G * t.dfeedback;
  t.dfront_horizon =
      dcontrol.preview_distance / speed - control.preview_distance * dspeed / (speed * speed);
  t.drear_horizon = t.dfront_horizon + d_wheelbase_time;
  return t;
}

}  // namespace halfcar
