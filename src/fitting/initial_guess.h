#pragma once
// Global initializer: a coarse grid over the hysteresis shape (A, beta, gamma, n), and for
// each shape the force parameters alpha k, (1-alpha) k, c and F0 by linear least squares
// (the force is linear in them once z is known). Cheap, needs no guess, and lands in the
// basin of the right local minimum far more reliably than a fixed default.
#include <vector>

#include "fitting/fit_options.h"
#include "fitting/loop_data.h"

namespace halfcar {

struct InitialCandidate {
  SharedVector parameters{};
  double cost = 0.0;  // [N^2] half the sum of squared force residuals (z(0) as fixed or 0)
};

// The `count` best grid candidates, best first, inside the bounds and with fixed values
// imposed. The grid spans saturation displacements z_u = (A/(beta+gamma))^(1/n) from 0.03 to
// 3 times the largest displacement amplitude, gamma/(beta+gamma) from 0.1 to 1.3, and
// n in {1, 2, 3} (when n is estimated).
std::vector<InitialCandidate> GridInitialGuesses(const std::vector<LoopData>& loops,
                                                 const FitOptions& options, int count);

}  // namespace halfcar
