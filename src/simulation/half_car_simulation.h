#pragma once
// Time integration of one road realization through the full nonlinear half car (Bouc–Wen
// law for z, NonlinearHalfCar::Rate) under the preview LQR designed on the equivalent linear
// model: u = -K x + u_ff(t), with the feedforward u_ff = -R^-1 G' r(t) depending only on the
// road ahead and therefore sampled for the whole record before integrating.
//
// Integrator: classical RK4 with a fixed step dt. The inputs (road velocities, feedforward)
// are analytic sums of cosines sampled exactly at the stage times t, t + dt/2, t + dt, so no
// interpolation error enters; the closed-loop poles (|lambda| ~ 1e2 1/s) sit far inside the
// RK4 stability region for dt ~ 1e-3 s and the error O((lambda dt)^4) is far below the
// sampling error of the statistics (the dt-halving test checks this). An adaptive or
// implicit scheme buys nothing here: the excitation is broadband up to the cut-off, so the
// step is set by the road, not by stiffness.
#include <vector>

#include <Eigen/Core>

#include "control/preview_lqr.h"
#include "model/half_car_model.h"
#include "response/half_car_response.h"
#include "road/road_profile.h"
#include "simulation/monte_carlo_options.h"
#include "simulation/preview_feedforward.h"

namespace halfcar {

// Columns of RealizationInputs::samples.
namespace input {
inline constexpr int kFrontRoadVelocity = 0;  // [m/s] hf'
inline constexpr int kRearRoadVelocity = 1;   // [m/s] hr'(t) = hf'(t - (a + b) / V)
inline constexpr int kFrontFeedforward = 2;   // [N] u_ff front
inline constexpr int kRearFeedforward = 3;    // [N] u_ff rear
inline constexpr int kCount = 4;
}  // namespace input

// Inputs on the half-step grid t_j = j dt / 2, j = 0..2 steps: (2 steps + 1) x input::kCount.
struct RealizationInputs {
  double time_step = 0;         // [s] dt
  Eigen::MatrixXd samples;
  SeriesSampling sampling = SeriesSampling::kAuto;  // route used to sample the series
};

// Samples road velocities and preview feedforward of `road` for `steps` steps of `dt` into
// `inputs`, reusing its storage and the workspace's buffers. `wheelbase_delay` [s] = (a + b) / V.
void BuildRealizationInputs(const RoadProfile& road, const PreviewFeedforward& feedforward,
                            double wheelbase_delay, double dt, int steps, SeriesSampling method,
                            SpectralSamplingWorkspace& workspace, RealizationInputs& inputs);
// The same into new storage.
RealizationInputs BuildRealizationInputs(const RoadProfile& road,
                                         const PreviewFeedforward& feedforward,
                                         double wheelbase_delay, double dt, int steps,
                                         SeriesSampling method = SeriesSampling::kAuto);

struct SimulationSettings {
  int steps = 0;
  int transient_steps = 0;  // outputs at steps n >= transient_steps enter the statistics
  Actuator actuator = Actuator::kActive;
  double speed = 0;  // [m/s] forward speed, for the bump-stop hits per km
  bool ride = true;  // accumulate the ride measures (RealizationResult::ride)
};

// Output time history, rows n = 0..steps (t = n dt); columns in output:: ordering with the
// control force as applied by the actuator.
struct TimeHistory {
  Eigen::VectorXd time;            // [s]
  Eigen::MatrixXd outputs;         // (steps + 1) x output::kCount
  Eigen::MatrixXd demanded_force;  // (steps + 1) x 2 [N], -K x + u_ff before the actuator law
};

struct RealizationResult {
  Eigen::VectorXd mean_square;  // output::kCount, time averages over the kept steps
  long samples = 0;             // kept steps
  Eigen::VectorXd ride;         // RideColumns values (simulation/ride_statistics.h)
};

// Integrates from rest. Throws SolverError when the state becomes non-finite.
RealizationResult SimulateRealization(const NonlinearHalfCar& model,
                                      const Eigen::Ref<const Eigen::MatrixXd>& feedback,
                                      const RealizationInputs& inputs,
                                      const SimulationSettings& settings,
                                      TimeHistory* history = nullptr);

// Up to kLanes (numerics/lanes.h) realizations of the same model, gains and settings at once,
// one per SIMD lane: each result is bit for bit what SimulateRealization gives it alone,
// whatever the other lanes hold and on any instruction set (numerics/lanes.h). The inputs have the same time
// step and at least 2 steps + 1 rows. `history` (optional) receives the first realization's.
// Throws SolverError for the first in order whose state became non-finite.
std::vector<RealizationResult> SimulateRealizations(
    const NonlinearHalfCar& model, const Eigen::Ref<const Eigen::MatrixXd>& feedback,
    const std::vector<const RealizationInputs*>& inputs, const SimulationSettings& settings,
    TimeHistory* history = nullptr);

}  // namespace halfcar
