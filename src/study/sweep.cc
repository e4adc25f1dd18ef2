#include "study/sweep.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace halfcar {

std::vector<std::vector<double>> SweepPoints(const StudySpec& spec) {
  std::vector<std::vector<double>> points;
  const size_t n = spec.variables.size();
  if (n == 0) return points;
  if (!spec.grid) {
    for (size_t i = 0; i < spec.variables[0].values.size(); ++i) {
      std::vector<double> p(n);
      for (size_t k = 0; k < n; ++k) p[k] = spec.variables[k].values[i];
      points.push_back(p);
    }
    return points;
  }
  std::vector<size_t> index(n, 0);
  while (true) {
    std::vector<double> p(n);
    for (size_t k = 0; k < n; ++k) p[k] = spec.variables[k].values[index[k]];
    points.push_back(p);
    size_t k = n;
    while (k > 0) {
      --k;
      if (++index[k] < spec.variables[k].values.size()) break;
      index[k] = 0;
      if (k == 0) return points;
    }
  }
}

}  // namespace halfcar
