#pragma once
// Goodness of fit of modelled against measured force.
#include <cstddef>
#include <vector>

namespace halfcar {

struct FitQuality {
  double rmse = 0.0;   // [N] root mean square of model - measured
  double nrmse = 0.0;  // [-] rmse / (max - min of the measured force)
  double r2 = 0.0;     // [-] 1 - sum of squared residuals / sum of squared deviations from the mean
  std::size_t samples = 0;
};

FitQuality ComputeFitQuality(const std::vector<double>& measured, const std::vector<double>& model);

}  // namespace halfcar
