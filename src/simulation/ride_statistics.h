#pragma once
// Ride measures from simulated time histories, the Monte Carlo counterparts of
// response/ride_metrics.h: ISO 2631-1 weighted accelerations (the Wk and We filters
// discretized exactly for the sampled, piecewise-linear signal), total values at the centre
// of gravity and the body points, the fraction of time beyond the rattle space with the
// bump-stop crossings counted per km, and the fraction of time a tyre would lift off.
// One vector of values per realization; PoolRide combines them with standard errors.
#include <vector>

#include <Eigen/Core>

#include "model/vehicle.h"
#include "numerics/lanes.h"
#include "numerics/linear_filter.h"
#include "response/half_car_response.h"
#include "response/iso2631_weighting.h"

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
  // Mean fourth power of the Wk-weighted vertical acceleration [m^4/s^8], place 0 the centre
  // of gravity, i the (i-1)th point: the vibration dose value's moment.
  int WeightedFourthPower(int place) const { return mean_squares() + 6 + place; }
  int count() const { return mean_squares() + 7 + points; }
};

// What RideAccumulator needs of the vehicle and the time step: the ISO 2631-1 Wk (8 states)
// and We (6 states) filters discretized exactly for a piecewise-linear signal
// (x' = Phi x + Gamma0 u_n + Gamma1 (u_{n+1} - u_n), y = C x), the body points, the rattle
// spaces and the tyre deflections at lift-off.
// The filters are cascades of second-order sections, so Phi is block lower triangular with 2 x 2
// blocks and C reads the last two sections' states (Wk: 4..7, We: 4..5): the constructor checks
// that the entries Add skips are zero to rounding and sets them to zero.
struct RideFilters {
  RideFilters(const VehicleParameters& vehicle, double time_step);
  // One past the last column of Phi's row i that can be nonzero.
  static constexpr int RowEnd(int i) { return 2 * (i / 2 + 1); }

  RideColumns columns;
  double time_step;
  double wk_phi[8][8], wk_g0[8], wk_g1[8], wk_c[8];
  double we_phi[6][6], we_g0[6], we_g1[6], we_c[6];
  std::vector<double> point_x;  // [m] body point positions
  double rattle[2], lift_off_deflection[2];  // [m] per axle, 0 front, 1 rear
  bool has_rattle[2];
};

// Accumulates the ride values of one realization (T = double) or of four side by side
// (T = Lanes, numerics/lanes.h, each lane bit for bit what T = double gives it).
template <typename T>
class alignas(kLaneAlignment) BasicRideAccumulator {
 public:
  using Mask = decltype(T{} < T{});
  explicit BasicRideAccumulator(const RideFilters& filters)
      : f_(filters), sums_(static_cast<size_t>(filters.columns.count()), T{}) {}

  // The outputs (output:: order, output::kCount values) of step n = 0, 1, ... in turn: every
  // step from the start, so that the filters run through the transient; `kept` steps enter
  // the statistics.
  HALFCAR_LANES_INLINE void Add(const T* o, bool kept);

  // RideColumns values of `lane` (0 for T = double); `speed` [m/s] turns crossings into per km.
  Eigen::VectorXd Values(double speed, int lane = 0) const;
  const RideColumns& columns() const { return f_.columns; }

 private:
  const RideFilters& f_;
  alignas(kLaneAlignment) T wk_state_[8][2] = {};  // heave, pitch
  T we_state_[6] = {};
  T last_heave_{}, last_pitch_{};
  bool started_ = false, last_kept_ = false;
  Mask above_[2] = {}, below_[2] = {};
  std::vector<T, LaneAllocator<T>> sums_;
  long kept_ = 0;
};

// One realization's accumulator with the filters it owns.
class RideAccumulator {
 public:
  RideAccumulator(const VehicleParameters& vehicle, double time_step)
      : filters_(vehicle, time_step), accumulator_(filters_) {}
  RideAccumulator(const RideAccumulator&) = delete;  // accumulator_ refers to filters_
  RideAccumulator& operator=(const RideAccumulator&) = delete;
  void Add(const Eigen::Matrix<double, output::kCount, 1>& o, bool kept) {
    accumulator_.Add(o.data(), kept);
  }
  Eigen::VectorXd Values(double speed) const { return accumulator_.Values(speed); }
  const RideColumns& columns() const { return filters_.columns; }

 private:
  RideFilters filters_;
  BasicRideAccumulator<double> accumulator_;
};

template <typename T>
HALFCAR_LANES_INLINE void BasicRideAccumulator<T>::Add(const T* o, bool kept) {
  namespace out = output;
  const T heave = o[out::kHeaveAcceleration], pitch = o[out::kPitchAcceleration];
  if (started_) {
    // First-order hold from the previous sample to this one; new states from the old ones.
    const T rise[2] = {heave - last_heave_, pitch - last_pitch_};
    const T last[2] = {last_heave_, last_pitch_};
    T wk_next[8][2], we_next[6];
    // Phi is block lower triangular (RideFilters): row i ends at column RideFilters::RowEnd(i).
    for (int i = 0; i < 8; ++i) {
      for (int c = 0; c < 2; ++c) {
        T acc = f_.wk_phi[i][0] * wk_state_[0][c];
        for (int k = 1; k < RideFilters::RowEnd(i); ++k) acc += f_.wk_phi[i][k] * wk_state_[k][c];
        wk_next[i][c] = acc + f_.wk_g0[i] * last[c] + f_.wk_g1[i] * rise[c];
      }
    }
    for (int i = 0; i < 6; ++i) {
      T acc = f_.we_phi[i][0] * we_state_[0];
      for (int k = 1; k < RideFilters::RowEnd(i); ++k) acc += f_.we_phi[i][k] * we_state_[k];
      we_next[i] = acc + f_.we_g0[i] * last[1] + f_.we_g1[i] * rise[1];
    }
    for (int i = 0; i < 8; ++i) {
      wk_state_[i][0] = wk_next[i][0];
      wk_state_[i][1] = wk_next[i][1];
    }
    for (int i = 0; i < 6; ++i) we_state_[i] = we_next[i];
  }
  started_ = true;
  last_heave_ = heave;
  last_pitch_ = pitch;
  const T stroke[2] = {o[out::kFrontStroke], o[out::kRearStroke]};
  if (kept) {
    const RideColumns& c = f_.columns;
    // C reads the last section only (RideFilters).
    T wz = f_.wk_c[4] * wk_state_[4][0], wp = f_.wk_c[4] * wk_state_[4][1];
    for (int k = 5; k < 8; ++k) {
      wz += f_.wk_c[k] * wk_state_[k][0];
      wp += f_.wk_c[k] * wk_state_[k][1];
    }
    T we = f_.we_c[4] * we_state_[4];
    we += f_.we_c[5] * we_state_[5];
    const T pitch_term = kIso2631PitchFactor * kIso2631PitchFactor * we * we;
    const T wz2 = wz * wz;
    sums_[RideColumns::kHeaveWeighted] += wz2;
    sums_[RideColumns::kPitchWeighted] += we * we;
    sums_[RideColumns::kCgTotal] += wz2 + pitch_term;
    sums_[static_cast<size_t>(c.WeightedFourthPower(0))] += wz2 * wz2;
    for (int i = 0; i < c.points; ++i) {
      const double x = f_.point_x[static_cast<size_t>(i)];
      const T v = heave + x * pitch, vw = wz + x * wp;
      const T vw2 = vw * vw;
      sums_[static_cast<size_t>(c.PointVertical(i))] += v * v;
      sums_[static_cast<size_t>(c.PointWeighted(i))] += vw2;
      sums_[static_cast<size_t>(c.PointTotal(i))] += vw2 + pitch_term;
      sums_[static_cast<size_t>(c.WeightedFourthPower(i + 1))] += vw2 * vw2;
    }
    const T tyre[2] = {o[out::kFrontTyreDeflection], o[out::kRearTyreDeflection]};
    for (int a = 0; a < 2; ++a) {
      sums_[static_cast<size_t>(c.LiftOff(a))] += OneWhere(tyre[a] > f_.lift_off_deflection[a]);
      if (!f_.has_rattle[a]) continue;
      const Mask above = stroke[a] > f_.rattle[a], below = stroke[a] < -f_.rattle[a];
      sums_[static_cast<size_t>(c.BeyondRattleSpace(a))] += OneWhere(Or(above, below));
      // A hit: the stroke goes beyond +s upwards or beyond -s downwards between two kept steps.
      if (last_kept_) {
        sums_[static_cast<size_t>(c.BumpStopHitsPerKm(a))] +=
            OneWhere(Or(AndNot(above, above_[a]), AndNot(below, below_[a])));
      }
    }
    ++kept_;
  }
  for (int a = 0; a < 2; ++a) {
    above_[a] = stroke[a] > f_.rattle[a];
    below_[a] = stroke[a] < -f_.rattle[a];
  }
  last_kept_ = kept;
}

struct RideStatistics {
  RideColumns columns;
  Eigen::VectorXd value;           // rms for the mean-square columns, means for the others
  Eigen::VectorXd standard_error;  // of value
  Eigen::VectorXd lower, upper;    // 95 % confidence interval of value (as PoolRms for rms)
};

// `samples`: R x columns.count() (R >= 2), one row per realization.
RideStatistics PoolRide(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RideColumns& columns);

}  // namespace halfcar
