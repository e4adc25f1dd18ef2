#pragma once
// What a fit may change and how: fixed values, bounds, initial guess, loss, starts.
#include <array>
#include <optional>
#include <string>

#include "fitting/fit_parameters.h"

namespace halfcar::fitting {

enum class LossKind { kNone, kHuber, kSoftL1, kCauchy };

struct FitOptions {
  // Parameters held at a value (the rest are estimated).
  std::array<std::optional<double>, kNumShared> fixed{};
  // Box bounds of the estimated parameters.
  SharedVector lower{};
  SharedVector upper{};
  // Initial guess of some or all parameters; missing ones come from the data.
  std::array<std::optional<double>, kNumShared> initial{};
  // Initial hysteretic displacement of every loop held at this value; estimated per loop
  // when empty.
  std::optional<double> fixed_initial_z;
  LossKind loss = LossKind::kNone;
  double loss_scale = 1.0;  // [N] residual size where the robust loss starts to discount
  int starts = 1;           // local solves from the best initial candidates (and the guess)
  int max_iterations = 200;

  FitOptions();
};

// Name of a loss ("none", "huber", "soft_l1", "cauchy").
std::string ToString(LossKind loss);

// The parameter that removes the scaling freedom of z (fit_parameters.h): the first of A,
// stiffness, alpha, beta, gamma the options fix, or A when none is (then held at 1).
struct Gauge {
  int parameter = kA;
  double value = 1.0;
  bool by_default = true;  // A = 1 was imposed because the options fixed none of them
};
Gauge ChooseGauge(const FitOptions& options);

}  // namespace halfcar::fitting
