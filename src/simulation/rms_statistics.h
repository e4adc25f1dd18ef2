#pragma once
// Pooling of per-realization mean squares into rms estimates with sampling uncertainty.
// Realizations are independent, each gives a time-averaged mean square m_r of an output:
//   pooled rms = sqrt(mean_r m_r),
//   standard error of the mean square  se_m = std_r(m_r) / sqrt(R),
//   standard error of the rms (delta method)  se = se_m / (2 rms),
//   interval at level p: [sqrt(max(0, m - t se_m)), sqrt(m + t se_m)], t the Student-t
//   quantile with R - 1 degrees of freedom (the interval of the mean square mapped by sqrt).
#include <Eigen/Core>

namespace halfcar {

struct RmsStatistics {
  int realizations = 0;
  double level = 0.95;            // confidence level of [lower, upper]
  Eigen::VectorXd rms;            // per output
  Eigen::VectorXd standard_error; // of the rms
  Eigen::VectorXd lower, upper;   // confidence interval of the rms
};

// `mean_squares`: R x p (R >= 2). Throws std::invalid_argument for R < 2 or level not in (0,1).
RmsStatistics PoolRms(const Eigen::Ref<const Eigen::MatrixXd>& mean_squares, double level = 0.95);

// Two-sided interval half-width factor: the (1 + level)/2 quantile of Student's t.
double StudentTQuantile(double level, int degrees_of_freedom);

}  // namespace halfcar
