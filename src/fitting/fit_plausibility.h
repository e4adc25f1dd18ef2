#pragma once
// Warnings about a fit whose data or result looks like a unit mistake: a displacement that
// reads as millimetres, a force that reads as kilonewtons, a stiffness far below any road
// vehicle's spring (what either mistake gives). Not errors: the fit result's `warnings`,
// one line each; the thresholds are in docs/fitting.md.
#include <string>
#include <vector>

#include "fitting/bouc_wen_fit.h"
#include "fitting/loop_data.h"

namespace halfcar {

namespace fit_plausibility {
inline constexpr double kMaxDisplacement = 0.5;  // [m] a suspension's whole travel is less
inline constexpr double kMinForce = 10.0;        // [N] the largest |force| of the loops
inline constexpr double kMinStiffness = 1000.0;  // [N/m] a bicycle's spring is stiffer
}  // namespace fit_plausibility

std::vector<std::string> FitPlausibilityWarnings(const std::vector<LoopData>& loops,
                                                 const FitResult& result);

}  // namespace halfcar
