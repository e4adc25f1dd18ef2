#include "fitting/fit_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace halfcar {

FitQuality ComputeFitQuality(const std::vector<double>& measured, const std::vector<double>& model) {
  FitQuality q;
  q.samples = measured.size();
  if (measured.empty() || model.size() != measured.size()) return q;
  double mean = 0.0;
  for (double f : measured) mean += f;
  mean /= static_cast<double>(measured.size());
  double ss_res = 0.0, ss_tot = 0.0;
  for (size_t i = 0; i < measured.size(); ++i) {
    ss_res += (model[i] - measured[i]) * (model[i] - measured[i]);
    ss_tot += (measured[i] - mean) * (measured[i] - mean);
  }
  const auto [lo, hi] = std::minmax_element(measured.begin(), measured.end());
  q.rmse = std::sqrt(ss_res / static_cast<double>(measured.size()));
  const double range = *hi - *lo;
  q.nrmse = range > 0.0 ? q.rmse / range : std::numeric_limits<double>::infinity();
  q.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : (ss_res == 0.0 ? 1.0 : -std::numeric_limits<double>::infinity());
  return q;
}

}  // namespace halfcar
