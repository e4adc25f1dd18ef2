#pragma once
// What a fit may change and how: fixed values, bounds, initial guess, loss, starts.
#include <array>
#include <optional>
#include <string>

#include "base/number_rule.h"
#include "fitting/fit_parameters.h"

namespace halfcar {

enum class LossKind { kNone, kHuber, kSoftL1, kCauchy };

struct FitOptions {
  // Parameters held at a value (the rest are estimated).
  std::array<std::optional<double>, fit_parameter::kNumShared> fixed{};
  // Box bounds of the estimated parameters.
  SharedVector lower{};
  SharedVector upper{};
  // Initial guess of some or all parameters; missing ones come from the data.
  std::array<std::optional<double>, fit_parameter::kNumShared> initial{};
  // Initial hysteretic displacement of every loop held at this value; estimated per loop
  // when empty.
  std::optional<double> fixed_initial_z;
  LossKind loss = LossKind::kNone;
  double loss_scale = 1.0;  // [N] residual size where the robust loss starts to discount
  int starts = 1;           // local solves from the best initial candidates (and the guess)
  int max_iterations = 200;

  FitOptions();

  // Fixed values, bounds and guesses admissible for their parameter (k, A > 0; alpha in
  // [0, 1]; c >= 0; n >= 1), lower < upper, guesses inside the bounds, loss_scale > 0,
  // starts in [1, 50], max_iterations in [1, 10000], and at least one parameter left to
  // estimate. On failure *why names the field by its spec key ("bounds/n: ...").
  bool IsValid(std::string* why) const;
};

// What a value of parameter p may be at all (bounds, fixed values and guesses obey it).
NumberRule AdmissibleRule(int p);

// Name of a loss ("none", "huber", "soft_l1", "cauchy").
std::string ToString(LossKind loss);

// The parameter that removes the scaling freedom of z (fit_parameters.h): the first of A,
// stiffness, alpha, beta, gamma the options fix, or A when none is (then held at 1).
struct Gauge {
  int parameter = fit_parameter::kA;
  double value = 1.0;
  bool by_default = true;  // A = 1 was imposed because the options fixed none of them
};
Gauge ChooseGauge(const FitOptions& options);

}  // namespace halfcar
