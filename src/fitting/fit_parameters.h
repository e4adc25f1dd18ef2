#pragma once
// The parameters a fit estimates, in the design spec's names, and their layout in the
// parameter vector Ceres sees. Force model (SI):
//   F = c x' + alpha k x + (1 - alpha) k z + F0,    z' = A x' - beta |z|^n x' - gamma |x'| z |z|^(n-1)
// plus one initial hysteretic displacement z(0) per loop (a separate one-element block).
#include <array>
#include <optional>
#include <string>

#include "model/bouc_wen.h"

namespace halfcar {

// Indices of the shared parameters in a SharedVector.
namespace fit_parameter {
enum : int {
  kStiffness = 0,  // k [N/m]
  kAlpha,          // alpha [-]
  kDamping,        // c [N s/m]
  kA,              // A [-]
  kBeta,           // beta [m^-n]
  kGamma,          // gamma [m^-n]
  kN,              // n [-]
  kForceOffset,    // F0 [N], sensor zero
  kNumShared
};
}  // namespace fit_parameter

// Name of parameter p in specs and reports ("stiffness", ..., "force_offset").
const std::string& ParamName(int p);
// Index of a name, or -1. "initial_z" is not in this list (it is per loop).
int ParamIndex(const std::string& name);

using SharedVector = std::array<double, fit_parameter::kNumShared>;

// Default box bounds: k > 0, 0 <= alpha <= 1, c >= 0, A > 0, n in [1, 10]; beta, gamma,
// F0 free. (Strict bounds are closed at 0; the optimum of a meaningful fit lies inside.)
double DefaultLowerBound(int p);
double DefaultUpperBound(int p);

// Views of a shared vector in the model's structs.
BoucWenParameters BoucWenOf(const SharedVector& p);

// Scaling z by s > 0 leaves F unchanged when (A, beta, gamma, (1-alpha)k) become
// (s A, s^(1-n) beta, s^(1-n) gamma, (1-alpha)k / s) with alpha k kept: the model has a
// one-parameter family of equivalent parameter sets (the gauge). Returns the member of the
// family of `p` with A = `new_A`.
SharedVector RescaleHysteresis(const SharedVector& p, double new_A);

}  // namespace halfcar
