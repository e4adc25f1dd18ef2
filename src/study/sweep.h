#pragma once
// Sweep points: the full grid of the variables' values or the listed points.
#include <vector>

#include "spec/study_spec.h"

namespace halfcar {

// Grid: the Cartesian product of the variables' values, the last variable varying fastest.
// Points: the i-th values of all variables together.
std::vector<std::vector<double>> SweepPoints(const StudySpec& spec);

}  // namespace halfcar
