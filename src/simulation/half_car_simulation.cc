#include "simulation/half_car_simulation.h"

#include <cmath>
#include <sstream>

#include "base/errors.h"
#include "simulation/ride_statistics.h"

namespace halfcar {

void BuildRealizationInputs(const RoadProfile& road, const PreviewFeedforward& feedforward,
                            double wheelbase_delay, double dt, int steps, SeriesSampling method,
                            SpectralSamplingWorkspace& workspace, RealizationInputs& out) {
  const Eigen::Index n = road.frequency().size();
  Eigen::MatrixXcd coef(n, input::kCount);
  coef.col(input::kFrontRoadVelocity) = road.VelocityCoefficients(0.0);
  coef.col(input::kRearRoadVelocity) = road.VelocityCoefficients(wheelbase_delay);
  coef.col(input::kFrontFeedforward).setZero();
  coef.col(input::kRearFeedforward).setZero();
  for (int wheel = 0; wheel < 2; ++wheel) {
    if (!feedforward.previewed(wheel)) continue;
    const int column = wheel == 0 ? input::kFrontRoadVelocity : input::kRearRoadVelocity;
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector2cd g = feedforward.Control(wheel, road.frequency()(k));
      coef(k, input::kFrontFeedforward) += g(0) * coef(k, column);
      coef(k, input::kRearFeedforward) += g(1) * coef(k, column);
    }
  }
  const SpectralSeries series = road.Series(coef);
  const double h = 0.5 * dt;
  out.time_step = dt;
  out.sampling = method == SeriesSampling::kAuto ? ChooseSampling(series, h) : method;
  SampleSpectralSeries(series, 0.0, h, 2 * static_cast<Eigen::Index>(steps) + 1, out.sampling,
                       workspace, out.samples);
}

RealizationInputs BuildRealizationInputs(const RoadProfile& road,
                                         const PreviewFeedforward& feedforward,
                                         double wheelbase_delay, double dt, int steps,
                                         SeriesSampling method) {
  SpectralSamplingWorkspace workspace;
  RealizationInputs out;
  BuildRealizationInputs(road, feedforward, wheelbase_delay, dt, steps, method, workspace, out);
  return out;
}

RealizationResult SimulateRealization(const NonlinearHalfCar& model,
                                      const Eigen::Ref<const Eigen::MatrixXd>& feedback,
                                      const RealizationInputs& inputs,
                                      const SimulationSettings& settings, TimeHistory* history) {
  using namespace state;
  const Eigen::Matrix<double, 2, kSize> K = feedback;
  const double dt = inputs.time_step;
  const bool clipped = settings.actuator == Actuator::kSemiActiveClipped;
  const VehicleParameters& vehicle = model.vehicle();
  const Eigen::MatrixXd& in = inputs.samples;

  // Rate with the actuator law; `applied`/`demanded` receive the forces used.
  auto rate = [&](const StateVector& x, Eigen::Index j, Eigen::Vector2d* applied,
                  Eigen::Vector2d* demanded) {
    const Eigen::Vector2d road(in(j, input::kFrontRoadVelocity), in(j, input::kRearRoadVelocity));
    Eigen::Vector2d u = -K * x;
    u(0) += in(j, input::kFrontFeedforward);
    u(1) += in(j, input::kRearFeedforward);
    if (demanded) *demanded = u;
    if (clipped) {
      // Power delivered to the suspension is u * (body velocity - wheel velocity).
      if (u(0) * (x(kFrontBodyVelocity) - x(kFrontWheelVelocity)) > 0) u(0) = 0;
      if (u(1) * (x(kRearBodyVelocity) - x(kRearWheelVelocity)) > 0) u(1) = 0;
    }
    if (applied) *applied = u;
    return model.Rate(x, u, road);
  };

  const int steps = settings.steps;
  if (history) {
    history->time.resize(steps + 1);
    history->outputs.resize(steps + 1, output::kCount);
    history->demanded_force.resize(steps + 1, 2);
  }
  Eigen::Matrix<double, output::kCount, 1> sum = Eigen::Matrix<double, output::kCount, 1>::Zero();
  Eigen::Matrix<double, output::kCount, 1> o;
  StateVector x = StateVector::Zero();
  RideAccumulator ride(vehicle, dt);
  long kept = 0;
  for (int n = 0; n <= steps; ++n) {
    Eigen::Vector2d u, demanded;
    const StateVector k1 = rate(x, 2 * n, &u, &demanded);
    if (!x.allFinite() || !k1.allFinite()) {
      std::ostringstream s;
      s << "time integration diverged at t = " << n * dt << " s (non-finite state)";
      throw SolverError(s.str());
    }
    if (settings.ride || n >= settings.transient_steps || history) {
      namespace out = output;
      o.setZero();
      for (const StateOutputTerm& t : kStateOutputTerms) o(t.output) += t.coefficient * x(t.state);
      o(out::kFrontControlForce) = u(0);
      o(out::kRearControlForce) = u(1);
      const Eigen::Vector2d acc =
          BodyAccelerations(vehicle, k1(kFrontBodyVelocity), k1(kRearBodyVelocity));
      o(out::kHeaveAcceleration) = acc(0);
      o(out::kPitchAcceleration) = acc(1);
      if (n >= settings.transient_steps) {
        sum += o.cwiseAbs2();
        ++kept;
      }
      if (settings.ride) ride.Add(o, n >= settings.transient_steps);
      if (history) {
        history->time(n) = n * dt;
        history->outputs.row(n) = o.transpose();
        history->demanded_force.row(n) = demanded.transpose();
      }
    }
    if (n == steps) break;
    const StateVector k2 = rate(x + 0.5 * dt * k1, 2 * n + 1, nullptr, nullptr);
    const StateVector k3 = rate(x + 0.5 * dt * k2, 2 * n + 1, nullptr, nullptr);
    const StateVector k4 = rate(x + dt * k3, 2 * n + 2, nullptr, nullptr);
    x += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  RealizationResult r;
  r.samples = kept;
  r.mean_square = sum / static_cast<double>(std::max(kept, 1L));
  if (settings.ride) r.ride = ride.Values(settings.speed);
  return r;
}

}  // namespace halfcar
