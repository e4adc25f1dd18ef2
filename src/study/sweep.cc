#include "study/sweep.h"

namespace halfcar {

long SweepPointCount(const StudySpec& spec) {
  if (spec.variables.empty()) return 0;
  if (!spec.grid) return static_cast<long>(spec.variables.front().values.size());
  long count = 1;  // the spec limits a sweep to kMaxSweepDesigns
  for (const auto& v : spec.variables) count *= static_cast<long>(v.values.size());
  return count;
}

std::vector<std::vector<double>> SweepPoints(const StudySpec& spec, long first, long end) {
  const size_t n = spec.variables.size();
  std::vector<std::vector<double>> points;
  points.reserve(static_cast<size_t>(end - first));
  for (long i = first; i < end; ++i) {
    std::vector<double> p(n);
    // The point's index in mixed radix, the last variable the least significant digit.
    long rest = i;
    for (size_t k = n; k-- > 0;) {
      const auto& values = spec.variables[k].values;
      if (!spec.grid) {
        p[k] = values[static_cast<size_t>(i)];
        continue;
      }
      const long size = static_cast<long>(values.size());
      p[k] = values[static_cast<size_t>(rest % size)];
      rest /= size;
    }
    points.push_back(std::move(p));
  }
  return points;
}

}  // namespace halfcar
