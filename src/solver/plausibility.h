#pragma once
// Warnings about a design that is valid but looks like a unit mistake, or whose results lie
// where the model no longer describes the car: a roughness beyond the ISO 8608 classes or
// equal to a class's Gd(n0) (given in place of c), a speed that reads as km/h, a spring near
// its hysteretic bound, a car on its bump stops, a tyre off the road, a ride no road vehicle
// has. Not errors: the commands write them to the result's `warnings` and stderr, one line
// each. The thresholds are documented in docs/spec.md ("Plausibility warnings").
#include <string>
#include <vector>

#include "model/design_parameter.h"
#include "solver/design_evaluation.h"

namespace halfcar {

namespace plausibility {
inline constexpr double kMaxSpeed = 70.0;          // [m/s] 252 km/h; 108 km/h given as m/s is above
inline constexpr double kMaxSaturation = 0.5;      // sigma_z / z_u; 4.6 % of a Gaussian z beyond its bound
inline constexpr double kMaxExceedance = 0.10;     // of the time beyond the rattle space
inline constexpr double kMaxLiftOff = 0.01;        // of the time off the road
inline constexpr double kMaxTotalValue = 5.0;      // [m/s^2] ISO 2631-1 a_v, half of g
}  // namespace plausibility

// The warning about a value of an input field (speed, roughness), or "" if it is plausible.
std::string PlausibilityOfValue(DesignField field, double value);

// The warnings about the design's inputs (its road).
std::vector<std::string> InputPlausibility(const Design& design);

// The input warnings and those about the evaluation's results.
std::vector<std::string> PlausibilityWarnings(const Design& design, const DesignEvaluation& evaluation);

}  // namespace halfcar
