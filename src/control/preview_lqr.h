#pragma once
// Optimal LQR with road preview for the (equivalent linear) half car (docs/method.md §3):
// minimize J = integral of x'Qx + 2 x'Mu + u'Ru with the paper's weights
//   Q0 = diag(q_tyre_f, q_stroke_f, 0, 0, q_tyre_r, q_stroke_r, 0, 0, 0, 0), R0 = diag(rho_f, rho_r)
// and, with body-acceleration weights W = diag(q_heave, q_pitch) on a = Ca x + Da u,
//   Q = Q0 + Ca'W Ca,  R = R0 + Da'W Da,  M = Ca'W Da   (M = 0 without them: the paper's cost).
// u = -R^-1 ((G'S + M') x + G' r),  r' = -Ac' r - S D w',  Ac = A - G R^-1 (G'S + M'),
// S the stabilizing solution of the CARE of (A - G R^-1 M', G, Q - M R^-1 M', R).
// The controller knows the front road input over the horizon P_d / V and, with wheelbase
// preview, the rear one over P_d / V + (a + b) / V.
#include <optional>

#include <Eigen/Core>

#include "control/riccati.h"
#include "model/control_parameters.h"
#include "model/half_car_model.h"

namespace halfcar {

struct PreviewLqrGains {
  bool active = false;               // false: passive suspension, u = 0
  Eigen::MatrixXd S;                 // 10 x 10 Riccati solution (zero if passive)
  Eigen::MatrixXd feedback;          // 2 x 10, K = R^-1 (G' S + M')   (u = -K x - R^-1 G' r)
  Eigen::MatrixXd preview_input;     // 2 x 10, R^-1 G'
  Eigen::MatrixXd cross_feedback;    // 2 x 10, R^-1 M' (zero without body-acceleration weights)
  Eigen::MatrixXd Ac;                // closed loop A - G K
  Eigen::MatrixXd N;                 // G R^-1 G'
  double front_horizon = 0;          // [s] T1 = P_d / V
  double rear_horizon = 0;           // [s] T2 = T1 + (a + b) / V
  bool rear_previewed = false;       // wheelbase preview on (and control active)
  CareSolution care;                 // Riccati diagnostics (empty if passive)
};

// The paper's weights Q0 and R0 (diagonal).
Eigen::MatrixXd LqrStateWeight(const ControlParameters& control);
Eigen::MatrixXd LqrControlWeight(const ControlParameters& control);

// The body accelerations a = [heave at the centre of gravity, pitch] = Ca x + Da u of `model`
// (the body-velocity rows of A and G, combined as HeaveFromAxles and PitchFromAxles do).
struct BodyAccelerationMap {
  Eigen::Matrix<double, 2, 10> C;
  Eigen::Matrix2d D;
};
BodyAccelerationMap BodyAccelerationRows(const LinearHalfCar& model, const VehicleParameters& vehicle);

// The whole cost J = x'Qx + 2 x'Mu + u'Ru of `control` on `model` (see the top of this file).
struct LqrCost {
  Eigen::MatrixXd Q;  // 10 x 10
  Eigen::MatrixXd R;  // 2 x 2
  Eigen::MatrixXd M;  // 10 x 2 cross weight
};
LqrCost LqrCostWeights(const LinearHalfCar& model, const VehicleParameters& vehicle,
                       const ControlParameters& control);

// Designs the controller on `model`. A cold Riccati solve tries CareByEigenvectors, then the
// Schur method. `warm_S` (if given) starts it from a nearby solution instead; with
// `warm_closed_loop` (the modal decomposition of the closed loop that warm_S gave) it runs
// CareByChord first, CareByEigenvectors if that fails and Newton–Kleinman from warm_S last.
// Throws SolverError when no stabilizing solution exists.
PreviewLqrGains DesignPreviewLqr(const LinearHalfCar& model, const VehicleParameters& vehicle,
                                 const ControlParameters& control, double speed,
                                 const Eigen::MatrixXd* warm_S = nullptr,
                                 const CareOptions& care_options = {},
                                 const ModalDecomposition* warm_closed_loop = nullptr);

// The first-order change of the controller along a change of the design: the model's
// matrices (dmodel), the vehicle's wheelbase (dvehicle), the LQR weights and preview distance
// (dcontrol holds their derivatives), the speed (dspeed). `closed_loop` is the modal
// decomposition of gains.Ac. The CARE's change is CareSensitivity; the horizons
// T1 = P_d / V and T2 = T1 + (a + b) / V change with P_d, V and the cg distances.
struct PreviewLqrTangent {
  Eigen::MatrixXd dS, dfeedback, dpreview_input, dAc, dN;
  double dfront_horizon = 0, drear_horizon = 0;
};
PreviewLqrTangent DifferentiatePreviewLqr(const LinearHalfCar& model,
                                          const LinearHalfCarTangent& dmodel,
                                          const VehicleParameters& vehicle,
                                          const VehicleParameters& dvehicle,
                                          const ControlParameters& control,
                                          const ControlParameters& dcontrol, double speed,
                                          double dspeed, const PreviewLqrGains& gains,
                                          const ModalDecomposition& closed_loop);

}  // namespace halfcar
