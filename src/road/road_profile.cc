#include "road/road_profile.h"

#include <cmath>
#include <complex>

namespace halfcar {

RoadProfile::RoadProfile(const RoadParameters& road, const RoadSpectrumOptions& options,
                         std::mt19937_64& rng) {
  const int n = options.frequencies;
  spacing_ = 2.0 * M_PI * options.cutoff_frequency / n;
  frequency_.resize(n);
  offset_.resize(n);
  amplitude_.resize(n);
  phase_.resize(n);
  for (int k = 0; k < n; ++k) phase_(k) = 2.0 * M_PI * UniformUnit(rng);
  const double cv = road.roughness * road.speed;
  for (int k = 0; k < n; ++k) {
    const double nominal = (k + 0.5) * spacing_;
    offset_(k) = (UniformUnit(rng) - 0.5) * options.jitter * spacing_;
    frequency_(k) = nominal + offset_(k);
    // sqrt(2 S_h dw) with S_h = 2 c V / w^2 at the nominal frequency.
    amplitude_(k) = std::sqrt(2.0 * 2.0 * cv / (nominal * nominal) * spacing_);
  }
}

double RoadProfile::Displacement(double t, double delay) const {
  double h = 0;
  for (Eigen::Index k = 0; k < frequency_.size(); ++k) {
    h += amplitude_(k) * std::cos(frequency_(k) * (t - delay) + phase_(k));
  }
  return h;
}

double RoadProfile::Velocity(double t, double delay) const {
  double v = 0;
  for (Eigen::Index k = 0; k < frequency_.size(); ++k) {
    v -= amplitude_(k) * frequency_(k) * std::sin(frequency_(k) * (t - delay) + phase_(k));
  }
  return v;
}

Eigen::VectorXcd RoadProfile::DisplacementCoefficients(double delay) const {
  Eigen::VectorXcd x(frequency_.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    x(k) = std::polar(amplitude_(k), phase_(k) - frequency_(k) * delay);
  }
  return x;
}

Eigen::VectorXcd RoadProfile::VelocityCoefficients(double delay) const {
  Eigen::VectorXcd x = DisplacementCoefficients(delay);
  for (Eigen::Index k = 0; k < x.size(); ++k) x(k) *= std::complex<double>(0.0, frequency_(k));
  return x;
}

SpectralSeries RoadProfile::Series(const Eigen::MatrixXcd& coefficients) const {
  return {spacing_, offset_, coefficients};
}

}  // namespace halfcar
