#include "study/progress.h"

#include <cmath>
#include <cstdio>

namespace halfcar {

Progress::Progress(std::string label, long total, bool enabled, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), enabled_(enabled),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::Update(long done, long failed, std::optional<double> best, bool feasible) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::seconds(1)) return;
  last_ = now;
  printed_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Appended, not "literal" + std::string: GCC 12 reports a false -Wrestrict for those.
  std::string line = "halfcar run: ";
  line.append(label_).append(": ").append(std::to_string(done));
  if (total_ > 0) line.append("/").append(std::to_string(total_));
  line.append(" ").append(unit_).append(", ").append(std::to_string(failed)).append(" failed");
  if (best) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, ", best %.6g%s", *best, feasible ? "" : " (infeasible)");
    line += buffer;
  }
  if (total_ > 0 && done > 0 && done < total_) {
    const double eta = elapsed * static_cast<double>(total_ - done) / static_cast<double>(done);
    line.append(", ETA ").append(std::to_string(static_cast<long>(std::ceil(eta)))).append(" s");
  } else {
    line.append(", ").append(std::to_string(static_cast<long>(elapsed))).append(" s");
  }
  std::fprintf(stderr, "%s\n", line.c_str());
}

std::function<void(int, double, bool)> Progress::OptimizerCallback() {
  return [this](int evaluations, double best, bool feasible) {
    Update(evaluations, 0, std::isfinite(best) ? std::optional<double>(best) : std::nullopt,
           feasible);
  };
}

void Progress::Finish(long done, long failed) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (!printed_) return;
  std::fprintf(stderr, "halfcar run: %s: done, %ld %s, %ld failed, %.1f s\n",
               label_.c_str(), done, unit_.c_str(), failed,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
}

}  // namespace halfcar
