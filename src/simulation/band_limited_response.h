#pragma once
// Equivalent-linear reference for a band-limited road (docs/method.md §7): the simulated road
// has no velocity content above the cut-off, which the white-noise theory keeps; tyre
// deflection comes out a few per cent lower for that reason alone. This is the covariance of
// the outputs of the linear closed loop for road velocity with two-sided PSD c V on
// |w| <= w_c and zero outside:
//   E[o o'] = 2 c V integral_0^{w_c} Re(o(w) o(w)^H) dw,
// with the steady-state response to w_f' = e^{i w t}, w_r' = e^{i w (t - (a + b)/V)}:
//   r = sum_i r_i(w) w_i',   x = (i w I - Ac)^-1 (D w' - N r),   o = Ox x + Or r.
// Gauss–Legendre panels narrow enough to resolve e^{i w T} oscillation and the resonances.
// As w_c -> infinity it tends to ComputeHalfCarResponse (a cross-check in the tests).
#include "control/preview_lqr.h"
#include "response/half_car_response.h"

namespace halfcar {

// `weighted` (optional) receives the covariance of the ISO 2631-1 weighted body outputs
// (response/ride_metrics.h, weighted:: order) over the same band, |W(i w)|^2 in the integrand.
HalfCarResponse BandLimitedHalfCarResponse(const VehicleParameters& vehicle,
                                           const LinearHalfCar& model,
                                           const PreviewLqrGains& gains,
                                           const ControlParameters& control,
                                           const RoadParameters& road, double cutoff,  // [rad/s]
                                           Eigen::Matrix3d* weighted = nullptr);

}  // namespace halfcar
