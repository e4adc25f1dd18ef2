#pragma once
// Ride measures as suspension engineers use them, from the stationary Gaussian response:
//   comfort:      ISO 2631-1 weighted accelerations (Wk vertical, We pitch) at the centre of
//                 gravity and at body points, their total value and comfort reaction;
//   road holding: dynamic tyre load against the static load, lift-off probability;
//   working space: bump-stop exceedance probability and hits per km (Rice's formula).
// Points are rigid-body points of the pitching body: vertical acceleration heave + x pitch
// (small angles, x forward, pitch positive nose up).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/preview_lqr.h"
#include "model/half_car_model.h"
#include "model/road_parameters.h"
#include "model/vehicle.h"
#include "numerics/dual.h"
#include "numerics/linear_filter.h"
#include "numerics/modal_decomposition.h"
#include "response/half_car_response.h"

namespace halfcar {

// The weighted body outputs, in this order: Wk on heave, Wk on pitch (so that Wk at a point x
// is row 0 + x row 1, the filter being linear), We on pitch.
namespace weighted {
inline constexpr int kHeaveWk = 0;  // [m/s^2]
inline constexpr int kPitchWk = 1;  // [rad/s^2]
inline constexpr int kPitchWe = 2;  // [rad/s^2]
inline constexpr int kCount = 3;
// The output:: row each weighted output filters.
inline constexpr int kOutputRows[kCount] = {output::kHeaveAcceleration,
                                            output::kPitchAcceleration,
                                            output::kPitchAcceleration};
}  // namespace weighted

// The weighting filter of each weighted output (weighted:: order: Wk, Wk, We) and the
// decomposition of their block-diagonal system (FilterModes): constants, built once.
const std::vector<LinearFilter>& WeightedBodyFilters();
const ModalDecomposition& WeightedBodyFilterModes();

struct PointComfort {
  std::string name;               // "cg" for the centre of gravity
  double x = 0;                   // [m] forward of the centre of gravity
  double vertical_acceleration = 0;           // [m/s^2] rms, unweighted
  double vertical_acceleration_weighted = 0;  // [m/s^2] rms, Wk
  double total_value = 0;         // [m/s^2] a_v = sqrt(a_wz^2 + (0.40 m/rad a_w,pitch)^2)
  std::string reaction;           // ISO 2631-1 Annex C label of total_value
};

struct AxleRoadHolding {
  double static_load = 0;               // [N]
  double dynamic_load = 0;              // [N] rms of k_t times the tyre deflection
  double dynamic_load_coefficient = 0;  // [-] dynamic / static
  double lift_off_probability = 0;      // [-] P(dynamic load < -static), Gaussian
};

struct AxleWorkingSpace {
  double rattle_space = 0;            // [m]
  double exceedance_probability = 0;  // [-] P(|stroke| > rattle space), Gaussian
  double bump_stop_hits_per_km = 0;   // [1/km] up-crossings of +s and down-crossings of -s
};

struct RideMetrics {
  double heave_acceleration_weighted = 0;  // [m/s^2] Wk at the centre of gravity
  double pitch_acceleration_weighted = 0;  // [rad/s^2] We
  PointComfort cg;
  std::vector<PointComfort> points;        // as in VehicleParameters::points
  AxleRoadHolding front_road_holding, rear_road_holding;
  std::optional<AxleWorkingSpace> front_working_space, rear_working_space;
};

// Covariance E[f f'] of the weighted outputs (weighted::kCount), exactly: the weighting
// filters' states are appended to the closed loop's spectral decomposition. `loop_modes`
// (optional): the decomposition of gains.Ac, which spares a new one.
Eigen::Matrix3d WeightedBodyCovariance(const VehicleParameters& vehicle,
                                       const LinearHalfCar& model, const PreviewLqrGains& gains,
                                       const RoadParameters& road,
                                       const ModalDecomposition* loop_modes = nullptr);

// The measures from the output covariance (output::kCount square, E[o o']) and the weighted
// covariance. `speed` [m/s] converts crossing rates to per km.
RideMetrics RideMetricsFromCovariance(const VehicleParameters& vehicle, double speed,
                                      const Eigen::MatrixXd& covariance,
                                      const Eigen::Matrix3d& weighted_covariance);

// Both steps for the converged equivalent-linear design (`response` its output covariance).
RideMetrics ComputeRideMetrics(const VehicleParameters& vehicle, const RoadParameters& road,
                               const LinearHalfCar& model, const PreviewLqrGains& gains,
                               const HalfCarResponse& response,
                               const ModalDecomposition* loop_modes = nullptr);

// Rice's formula: mean rate [1/s] at which a zero-mean stationary Gaussian process with rms
// `sigma` and rms derivative `sigma_rate` crosses +level upwards; crossings of +level up and
// of -level down together are twice this.
// T is double or Dual (numerics/dual.h), whose derivative is the formula's.
template <typename T>
T RiceCrossingRate(const T& level, const T& sigma, const T& sigma_rate) {
  using std::exp;
  if (!(ValueOf(sigma) > 0.0)) return T(0.0);
  const T u = level / sigma;
  return sigma_rate / (2.0 * M_PI * sigma) * exp(-0.5 * u * u);
}

// P(X < -level) for X ~ N(0, sigma^2); 0 for sigma = 0 (a step there: 0 for level > 0, 1 for
// level < 0, 1/2 at 0, with derivative 0).
template <typename T>
T GaussianLowerTail(const T& level, const T& sigma) {
  using std::erfc;
  if (!(ValueOf(sigma) > 0.0)) {
    return T(ValueOf(level) > 0.0 ? 0.0 : (ValueOf(level) < 0.0 ? 1.0 : 0.5));
  }
  return 0.5 * erfc(level / (sigma * M_SQRT2));
}

}  // namespace halfcar
