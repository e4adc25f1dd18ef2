#pragma once
// Sweep points (full grid or listed points) and their parallel evaluation.
#include <functional>
#include <vector>

#include "spec/study_spec.h"

namespace halfcar {

// Grid: the Cartesian product of the variables' values, the last variable varying fastest.
// Points: the i-th values of all variables together.
std::vector<std::vector<double>> SweepPoints(const StudySpec& spec);

// Calls work(i) for i in [0, count) on `threads` threads (work must be thread-safe). The
// first exception thrown by any call is rethrown after all threads stopped.
void ParallelFor(long count, int threads, const std::function<void(long)>& work);

}  // namespace halfcar
