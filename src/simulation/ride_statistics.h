#pragma once
// Ride measures from simulated time histories, the Monte Carlo counterparts of
// response/ride_metrics.h: ISO 2631-1 weighted accelerations (the Wk and We filters
// discretized exactly for the sampled, piecewise-linear signal), total values at the centre
// of gravity and the body points, the fraction of time beyond the rattle space with the
// bump-stop crossings counted per km, and the fraction of time a tyre would lift off.
// One vector of values per realization; PoolRide combines them with standard errors.
#include <Eigen/Core>

#include "model/vehicle.h"
#include "numerics/linear_filter.h"
#include "response/half_car_response.h"

namespace halfcar {

// Where each per-realization value sits, for a vehicle with `points` body points. The first
// mean_squares() are mean squares (pooled into rms), the rest time fractions and rates
// (pooled as means).
struct RideColumns {
  int points = 0;
  static constexpr int kHeaveWeighted = 0;  // Wk at the centre of gravity [m^2/s^4]
  static constexpr int kPitchWeighted = 1;  // We [rad^2/s^4]
  static constexpr int kCgTotal = 2;        // a_v^2 at the centre of gravity
  int PointVertical(int i) const { return 3 + 3 * i; }
  int PointWeighted(int i) const { return 4 + 3 * i; }
  int PointTotal(int i) const { return 5 + 3 * i; }
  int mean_squares() const { return 3 + 3 * points; }
  // axle 0 front, 1 rear
  int BeyondRattleSpace(int axle) const { return mean_squares() + axle; }  // fraction of time
  int BumpStopHitsPerKm(int axle) const { return mean_squares() + 2 + axle; }
  int LiftOff(int axle) const { return mean_squares() + 4 + axle; }        // fraction of time
  int count() const { return mean_squares() + 6; }
};

// Accumulates one realization's ride values from its output samples.
class RideAccumulator {
 public:
  RideAccumulator(const VehicleParameters& vehicle, double time_step);

  // The outputs (output:: order) of step n = 0, 1, ... in turn: every step from the start,
  // so that the filters run through the transient; `kept` steps enter the statistics.
  void Add(const Eigen::Matrix<double, output::kCount, 1>& o, bool kept);

  // RideColumns values; `speed` [m/s] turns crossings into per km.
  Eigen::VectorXd Values(double speed) const;
  const RideColumns& columns() const { return columns_; }

 private:
  using Wk = Eigen::Matrix<double, 8, 8>;
  using We = Eigen::Matrix<double, 6, 6>;
  RideColumns columns_;
  Eigen::VectorXd x_;  // point positions [m]
  double time_step_;
  Wk wk_phi_;
  Eigen::Matrix<double, 8, 1> wk_g0_, wk_g1_;
  Eigen::Matrix<double, 1, 8> wk_c_;
  We we_phi_;
  Eigen::Matrix<double, 6, 1> we_g0_, we_g1_;
  Eigen::Matrix<double, 1, 6> we_c_;
  Eigen::Matrix<double, 8, 2> wk_state_ = Eigen::Matrix<double, 8, 2>::Zero();  // heave, pitch
  Eigen::Matrix<double, 6, 1> we_state_ = Eigen::Matrix<double, 6, 1>::Zero();
  double last_heave_ = 0, last_pitch_ = 0;
  bool started_ = false, last_kept_ = false;
  double rattle_[2], lift_off_deflection_[2];
  bool has_rattle_[2];
  bool above_[2] = {false, false}, below_[2] = {false, false};
  Eigen::VectorXd sums_;
  long kept_ = 0;
};

struct RideStatistics {
  RideColumns columns;
  Eigen::VectorXd value;           // rms for the mean-square columns, means for the others
  Eigen::VectorXd standard_error;  // of value
};

// `samples`: R x columns.count() (R >= 2), one row per realization.
RideStatistics PoolRide(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RideColumns& columns);

}  // namespace halfcar
