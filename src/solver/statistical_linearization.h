#pragma once
// The statistical-linearization fixed point (docs/method.md §5): the Bouc–Wen
// springs are replaced by dz/dt = C v + K z whose coefficients depend on the response
// statistics, which depend on the controller designed on the linear model:
//   (C_f, K_f, C_r, K_r) -> A -> CARE -> closed-loop response -> (v, z) statistics -> (C, K).
// Solved by Anderson acceleration (or plain relaxation) with the Riccati equation warm-started
// from the previous iterate: chord steps in the modal basis of the previous closed loop
// (which the response computation has already decomposed), Newton–Kleinman if they stall.
// When the iteration stalls or leaves C > 0, K < 0: globalized Newton from its best iterate,
// then continuation in the road roughness; a design none of them solves with sigma_z beyond
// the Bouc–Wen bound is reported as saturated (docs/method.md §5, §11).
#include <string>
#include <vector>

#include "control/preview_lqr.h"
#include "model/design.h"
#include "response/half_car_response.h"

namespace halfcar {

// Settings of the fixed point (the optional `linearization` block of a spec; field names are
// its keys).
struct LinearizationOptions {
  // kAnderson: Anderson mixing of the map's iterates (~4x fewer iterations than damped);
  // kNewton: Newton on G(x) - x with the exact Jacobian (solver/sensitivity.h);
  // kDamped: relaxation x + damping (G(x) - x).
  enum class Method { kAnderson, kNewton, kDamped };
  Method method = Method::kAnderson;
  double tolerance = 1e-10;           // relative change of (C_f, K_f, C_r, K_r), in [1e-15, 1e-2]
  int max_iterations = 300;           // in [1, 100000]
  double damping = 0.5;               // in (0, 1]: relaxation of the damped iteration, and of
                                      // the fallback step after a rejected Anderson proposal
  double anderson_mixing = 1.0;       // in (0, 1]: relaxation inside Anderson's update
  int anderson_depth = 4;             // in [1, 10]: previous residuals Anderson mixes

  // On failure *why names the field ("damping: 0 is not allowed (expected ...)").
  bool IsValid(std::string* why) const;
};

const char* ToString(LinearizationOptions::Method method);

// Which stage of the solver reached the fixed point: the direct iteration (options.method),
// globalized Newton from its best iterate, or continuation in the road roughness.
enum class FixedPointStage { kDirect, kNewton, kContinuation };
const char* ToString(FixedPointStage stage);

// A converged solution: SolveEquivalentLinearization returns nothing else (it throws).
struct EquivalentLinearSolution {
  FixedPointStage stage = FixedPointStage::kDirect;
  int iterations = 0;             // fixed-point map evaluations, all stages
  int jacobian_evaluations = 0;   // dG/dx, for the Newton steps
  int continuation_steps = 0;     // roughness steps of the continuation (0 without it)
  // sigma_z / z_u per axle, z_u = (A/(beta+gamma))^(1/n) the bound of the true hysteretic
  // displacement: at the linear start (C = A; the larger axle's) and at the solution. The
  // closure holds sigma_z below about 0.63 z_u however strong the excitation.
  double initial_saturation = 0;
  double front_saturation = 0;
  double rear_saturation = 0;
  // Final change of (C_f, K_f, C_r, K_r) on the physical scale: per axle
  // max(|dC| sigma_v, |dK| sigma_z) / (|C| sigma_v + |K| sigma_z) (docs/method.md §5).
  double residual = 0;
  // How the Riccati equation was solved, one count per iteration (control/riccati.h): the
  // cold start by eigenvectors (or Schur), the rest by chord steps in the previous closed
  // loop's modes, with Newton–Kleinman and Schur as fallbacks.
  int riccati_eigenvector_solves = 0;
  int riccati_schur_solves = 0;
  int riccati_chord_solves = 0;
  int riccati_newton_solves = 0;
  LinearizedHysteresis front, rear;
  LinearHalfCar model;            // equivalent linear model at (front, rear)
  PreviewLqrGains gains;          // controller designed on it
  HalfCarResponse response;       // response of that closed loop
  ModalDecomposition closed_loop; // modes of gains.Ac (the sensitivities work in them)
};

// Runs the fixed point for `design`. Throws SolverError (with the iteration and the last
// residual) when it does not converge within options.max_iterations, when the Riccati
// equation has no stabilizing solution, or when the closed loop is unstable; throws
// std::invalid_argument when !options.IsValid().
EquivalentLinearSolution SolveEquivalentLinearization(const Design& design,
                                                      const LinearizationOptions& options = {});

}  // namespace halfcar
