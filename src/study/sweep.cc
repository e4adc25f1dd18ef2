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

void ParallelFor(long count, int threads, const std::function<void(long)>& work) {
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    while (true) {
      const long i = next++;
      if (i >= count) return;
      try {
        work(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;  // stop handing out work
      }
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(std::max(1L, count))));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace halfcar
