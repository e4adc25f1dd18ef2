#pragma once
// One realization of the random road by the spectral representation (paper eq. 41 with the
// time restored, docs/method.md §7; Shinozuka and Jan):
//   h(t) = sqrt(2) sum_k sqrt(S_h(w_k) dw) cos(w'_k t + phi_k),  S_h = 2 c V / w^2 (one-sided),
//   w_k = (k - 1/2) dw, dw = 2 pi f_c / N, w'_k = w_k + delta_k,
// phi_k uniform in [0, 2 pi), delta_k uniform in [-jitter dw / 2, jitter dw / 2] (the jitter
// breaks the period 4 pi / dw of the nominal grid; the lower cut-off is 0 as in the paper).
// The road velocity is the analytic derivative of the same series, so the road seen by the
// model is exactly the one whose displacement is reported. Under the rear wheel the road is
// the front one delayed by (a + b) / V: the same series with phases phi_k - w'_k (a + b) / V.
#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "model/road_parameters.h"
#include "road/spectral_series.h"

namespace halfcar {

struct RoadSpectrumOptions {
  int frequencies = 1000;         // N, number of spectral lines
  double cutoff_frequency = 100;  // [Hz] f_c, upper end of the represented band
  double jitter = 0.05;           // [-] width of the frequency jitter as a fraction of dw, in [0, 1)
};

class RoadProfile {
 public:
  // Draws phases and jitter from `rng` (N phases, then N jitters).
  RoadProfile(const RoadParameters& road, const RoadSpectrumOptions& options,
              std::mt19937_64& rng);

  double spacing() const { return spacing_; }                  // [rad/s] dw
  const Eigen::VectorXd& frequency() const { return frequency_; }  // [rad/s] w'_k
  const Eigen::VectorXd& amplitude() const { return amplitude_; }  // [m] sqrt(2 S_h(w_k) dw)
  const Eigen::VectorXd& phase() const { return phase_; }          // [rad] phi_k

  // Direct evaluation of h(t - delay) [m] and dh/dt(t - delay) [m/s] (N cosines each).
  double Displacement(double t, double delay = 0) const;
  double Velocity(double t, double delay = 0) const;

  // Complex coefficients X_k of h(t - delay) = Re sum X_k e^{i w'_k t}; the velocity ones are
  // i w'_k X_k.
  Eigen::VectorXcd DisplacementCoefficients(double delay = 0) const;
  Eigen::VectorXcd VelocityCoefficients(double delay = 0) const;

  // A SpectralSeries over this profile's frequencies with the given coefficient columns.
  SpectralSeries Series(const Eigen::MatrixXcd& coefficients) const;

 private:
  double spacing_;
  Eigen::VectorXd frequency_, offset_, amplitude_, phase_;
};

// Uniform double in [0, 1) from the top 53 bits (the same on every standard library).
inline double UniformUnit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// The generator of realization `index` of a study with seed `seed`, independent of the order
// in which realizations are run.
inline std::mt19937_64 RealizationGenerator(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return std::mt19937_64(seq);
}

}  // namespace halfcar
