#include "simulation/rms_statistics.h"

#include <cmath>
#include <stdexcept>

#include <boost/math/distributions/students_t.hpp>

namespace halfcar {

double StudentTQuantile(double level, int degrees_of_freedom) {
  const boost::math::students_t dist(degrees_of_freedom);
  return boost::math::quantile(dist, 0.5 * (1.0 + level));
}

RmsStatistics PoolRms(const Eigen::Ref<const Eigen::MatrixXd>& mean_squares, double level) {
  const Eigen::Index R = mean_squares.rows(), p = mean_squares.cols();
  if (R < 2) throw std::invalid_argument("PoolRms: need at least 2 realizations");
  if (!(level > 0 && level < 1)) throw std::invalid_argument("PoolRms: level must be in (0, 1)");
  RmsStatistics s;
  s.realizations = static_cast<int>(R);
  s.level = level;
  s.rms.resize(p);
  s.standard_error.resize(p);
  s.lower.resize(p);
  s.upper.resize(p);
  const double t = StudentTQuantile(level, static_cast<int>(R - 1));
  for (Eigen::Index j = 0; j < p; ++j) {
    const Eigen::VectorXd m = mean_squares.col(j);
    const double mean = m.mean();
    const double var = (m.array() - mean).square().sum() / static_cast<double>(R - 1);
    const double se_m = std::sqrt(var / static_cast<double>(R));
    s.rms(j) = std::sqrt(mean);
    s.standard_error(j) = s.rms(j) > 0 ? se_m / (2.0 * s.rms(j)) : 0.0;
    s.lower(j) = std::sqrt(std::max(0.0, mean - t * se_m));
    s.upper(j) = std::sqrt(mean + t * se_m);
  }
  return s;
}

}  // namespace halfcar
