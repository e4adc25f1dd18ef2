#pragma once
// Sweep points: the full grid of the variables' values or the listed points, by index, so
// that a long sweep need not hold them all.
#include <vector>

#include "spec/study_spec.h"

namespace halfcar {

// Grid: the Cartesian product of the variables' values, the last variable varying fastest.
// Points: the i-th values of all variables together.
long SweepPointCount(const StudySpec& spec);
// Points first, ..., end - 1 (0 <= first <= end <= SweepPointCount(spec)).
std::vector<std::vector<double>> SweepPoints(const StudySpec& spec, long first, long end);
inline std::vector<std::vector<double>> SweepPoints(const StudySpec& spec) {
  return SweepPoints(spec, 0, SweepPointCount(spec));
}

}  // namespace halfcar
