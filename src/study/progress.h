#pragma once
// One-line progress reports on stderr for study runs: silent for the first second, then at
// most one line per second (evaluations, failures, best value, feasibility, ETA).
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

namespace halfcar {

class Progress {
 public:
  // `total` <= 0: unknown (no ETA). `enabled` false: never prints. `unit`: what is counted.
  Progress(std::string label, long total, bool enabled, std::string unit = "evaluations");
  // Thread-safe. `best` is the best objective so far (nothing if none yet).
  void Update(long done, long failed, std::optional<double> best = std::nullopt,
              bool feasible = true);
  // The reporter as an optimizer's progress callback (evaluations, best objective or NaN,
  // feasible); the Progress must outlive it.
  std::function<void(int, double, bool)> OptimizerCallback();
  // Prints a final line if anything was printed before.
  void Finish(long done, long failed);
  double Elapsed() const;  // [s]

 private:
  std::string label_, unit_;
  long total_;
  bool enabled_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mutex_;
};

}  // namespace halfcar
