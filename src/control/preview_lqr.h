#pragma once
// Optimal LQR with road preview for the (equivalent linear) half car (paper §3.1, physics
// notes §3): minimize J = integral of x'Qx + u'Ru with
//   Q = diag(q_tyre_f, q_stroke_f, 0, 0, q_tyre_r, q_stroke_r, 0, 0, 0, 0), R = diag(rho_f, rho_r),
// u = -R^-1 G' (S x + r),  r' = -Ac' r - S D w',  Ac = A - G R^-1 G' S.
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
  Eigen::MatrixXd feedback;          // 2 x 10, K = R^-1 G' S   (u = -K x - R^-1 G' r)
  Eigen::MatrixXd preview_input;     // 2 x 10, R^-1 G'
  Eigen::MatrixXd Ac;                // closed loop A - G K
  Eigen::MatrixXd N;                 // G R^-1 G'
  double front_horizon = 0;          // [s] T1 = P_d / V
  double rear_horizon = 0;           // [s] T2 = T1 + (a + b) / V
  bool rear_previewed = false;       // wheelbase preview on (and control active)
  CareSolution care;                 // Riccati diagnostics (empty if passive)
};

Eigen::MatrixXd LqrStateWeight(const ControlParameters& control);
Eigen::MatrixXd LqrControlWeight(const ControlParameters& control);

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
