#include "simulation/half_car_simulation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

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

namespace {

// What the integration of a batch reads and writes; the kernel below touches nothing else, so
// that it can be compiled for more than one instruction set.
struct alignas(kLaneAlignment) Batch {
  const NonlinearHalfCar* model;
  double minus_k[2][state::kSize];  // -K
  const double* column[input::kCount][kLanes];  // input columns per lane
  double dt;
  int steps, transient_steps;
  bool clipped, ride_wanted;
  BasicRideAccumulator<Lanes>* ride;
  TimeHistory* history;  // lane 0's, or null
  // Results
  Lanes sum[output::kCount];
  long kept;
  int diverged_step[kLanes];  // first step with a non-finite state, or -1
};

HALFCAR_LANES_INLINE Lanes InputAt(const Batch& b, int column, Eigen::Index j) {
  const double* const* c = b.column[column];
  return Lanes{c[0][j], c[1][j], c[2][j], c[3][j]};
}

// dx/dt with the actuator law at half step j; `applied`/`demanded` receive the forces used.
HALFCAR_LANES_INLINE void ClosedLoopRate(const Batch& b, const Lanes* x, Eigen::Index j, Lanes* dx,
                                         Lanes* applied, Lanes* demanded) {
  using namespace state;
  const Lanes road[2] = {InputAt(b, input::kFrontRoadVelocity, j),
                         InputAt(b, input::kRearRoadVelocity, j)};
  Lanes u[2];
  for (int i = 0; i < 2; ++i) {
    Lanes terms[kSize + 1];
    for (int k = 0; k < kSize; ++k) terms[k] = b.minus_k[i][k] * x[k];
    terms[kSize] = InputAt(b, i == 0 ? input::kFrontFeedforward : input::kRearFeedforward, j);
    u[i] = TreeSum(terms);
  }
  if (demanded) {
    demanded[0] = u[0];
    demanded[1] = u[1];
  }
  if (b.clipped) {
    // Power delivered to the suspension is u * (body velocity - wheel velocity).
    u[0] = Select(u[0] * (x[kFrontBodyVelocity] - x[kFrontWheelVelocity]) > 0.0, Broadcast(0.0), u[0]);
    u[1] = Select(u[1] * (x[kRearBodyVelocity] - x[kRearWheelVelocity]) > 0.0, Broadcast(0.0), u[1]);
  }
  if (applied) {
    applied[0] = u[0];
    applied[1] = u[1];
  }
  b.model->Rate(x, u, road, dx);
}

// Classical RK4 of every lane from rest.
HALFCAR_LANES_INLINE void Integrate(Batch& b) {
  using namespace state;
  namespace out = output;
  const VehicleParameters& vehicle = b.model->vehicle();
  const double dt = b.dt, half_dt = 0.5 * dt, sixth_dt = dt / 6.0;
  for (Lanes& s : b.sum) s = Broadcast(0.0);
  for (int& d : b.diverged_step) d = -1;
  b.kept = 0;
  Lanes x[kSize], k1[kSize], k2[kSize], k3[kSize], k4[kSize], stage[kSize], o[out::kCount];
  for (Lanes& v : x) v = Broadcast(0.0);
  LaneMask dead = Broadcast(0.0) != Broadcast(0.0);
  for (int n = 0; n <= b.steps; ++n) {
    Lanes u[2], demanded[2];
    ClosedLoopRate(b, x, 2 * static_cast<Eigen::Index>(n), k1, u, demanded);
    LaneMask bad = NonFinite(x[0]) | NonFinite(k1[0]);
    for (int i = 1; i < kSize; ++i) bad |= NonFinite(x[i]) | NonFinite(k1[i]);
    if (Any(AndNot(bad, dead))) {
      for (int l = 0; l < kLanes; ++l) {
        if (bad[l] && !dead[l]) b.diverged_step[l] = n;
      }
      dead |= bad;
      if (!Any(~dead)) return;
    }
    const bool kept = n >= b.transient_steps;
    if (b.ride_wanted || kept || b.history) {
      for (Lanes& v : o) v = Broadcast(0.0);
      for (const StateOutputTerm& t : kStateOutputTerms) o[t.output] += t.coefficient * x[t.state];
      o[out::kFrontControlForce] = u[0];
      o[out::kRearControlForce] = u[1];
      o[out::kHeaveAcceleration] = HeaveFromAxles(vehicle, k1[kFrontBodyVelocity], k1[kRearBodyVelocity]);
      o[out::kPitchAcceleration] = PitchFromAxles(vehicle, k1[kFrontBodyVelocity], k1[kRearBodyVelocity]);
      if (kept) {
        for (int c = 0; c < out::kCount; ++c) b.sum[c] += o[c] * o[c];
        ++b.kept;
      }
      if (b.ride_wanted) b.ride->Add(o, kept);
      if (b.history) {
        b.history->time(n) = n * dt;
        for (int c = 0; c < out::kCount; ++c) b.history->outputs(n, c) = o[c][0];
        b.history->demanded_force(n, 0) = demanded[0][0];
        b.history->demanded_force(n, 1) = demanded[1][0];
      }
    }
    if (n == b.steps) break;
    const Eigen::Index j = 2 * static_cast<Eigen::Index>(n);
    for (int i = 0; i < kSize; ++i) stage[i] = x[i] + half_dt * k1[i];
    ClosedLoopRate(b, stage, j + 1, k2, nullptr, nullptr);
    for (int i = 0; i < kSize; ++i) stage[i] = x[i] + half_dt * k2[i];
    ClosedLoopRate(b, stage, j + 1, k3, nullptr, nullptr);
    for (int i = 0; i < kSize; ++i) stage[i] = x[i] + dt * k3[i];
    ClosedLoopRate(b, stage, j + 2, k4, nullptr, nullptr);
    for (int i = 0; i < kSize; ++i) x[i] += sixth_dt * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

HALFCAR_LANE_KERNEL(IntegrateBatch, Batch, Integrate)

}  // namespace

std::vector<RealizationResult> SimulateRealizations(
    const NonlinearHalfCar& model, const Eigen::Ref<const Eigen::MatrixXd>& feedback,
    const std::vector<const RealizationInputs*>& inputs, const SimulationSettings& settings,
    TimeHistory* history) {
  const int count = static_cast<int>(inputs.size());
  if (count < 1 || count > kLanes) {
    throw std::invalid_argument("SimulateRealizations: 1 to " + std::to_string(kLanes) + " realizations");
  }
  if (feedback.rows() != 2 || feedback.cols() != state::kSize) {
    throw std::invalid_argument("SimulateRealizations: feedback must be 2 x " + std::to_string(state::kSize));
  }
  const Eigen::Index rows = 2 * static_cast<Eigen::Index>(settings.steps) + 1;
  for (const RealizationInputs* in : inputs) {
    if (in->samples.rows() < rows || in->samples.cols() != input::kCount ||
        in->time_step != inputs[0]->time_step) {
      throw std::invalid_argument("SimulateRealizations: inputs of another length or time step");
    }
  }
  Batch b;
  b.model = &model;
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < state::kSize; ++k) b.minus_k[i][k] = -feedback(i, k);
  }
  // Lanes beyond `count` repeat the last realization; their results are dropped.
  for (int l = 0; l < kLanes; ++l) {
    const RealizationInputs& in = *inputs[static_cast<size_t>(std::min(l, count - 1))];
    for (int c = 0; c < input::kCount; ++c) b.column[c][l] = in.samples.col(c).data();
  }
  b.dt = inputs[0]->time_step;
  b.steps = settings.steps;
  b.transient_steps = settings.transient_steps;
  b.clipped = settings.actuator == Actuator::kSemiActiveClipped;
  b.ride_wanted = settings.ride;
  std::optional<RideFilters> filters;
  std::optional<BasicRideAccumulator<Lanes>> ride;
  if (settings.ride) {
    filters.emplace(model.vehicle(), b.dt);
    ride.emplace(*filters);
  }
  b.ride = ride ? &*ride : nullptr;
  b.history = history;
  if (history) {
    history->time.resize(settings.steps + 1);
    history->outputs.resize(settings.steps + 1, output::kCount);
    history->demanded_force.resize(settings.steps + 1, 2);
  }
  IntegrateBatch(b);
  for (int l = 0; l < count; ++l) {
    if (b.diverged_step[l] >= 0) {
      std::ostringstream s;
      s << "time integration diverged at t = " << b.diverged_step[l] * b.dt
        << " s (non-finite state)";
      throw SolverError(s.str());
    }
  }
  std::vector<RealizationResult> results(static_cast<size_t>(count));
  for (int l = 0; l < count; ++l) {
    RealizationResult& r = results[static_cast<size_t>(l)];
    r.samples = b.kept;
    r.mean_square.resize(output::kCount);
    for (int c = 0; c < output::kCount; ++c) {
      r.mean_square(c) = b.sum[c][l] / static_cast<double>(std::max(b.kept, 1L));
    }
    if (settings.ride) r.ride = ride->Values(settings.speed, l);
  }
  return results;
}

RealizationResult SimulateRealization(const NonlinearHalfCar& model,
                                      const Eigen::Ref<const Eigen::MatrixXd>& feedback,
                                      const RealizationInputs& inputs,
                                      const SimulationSettings& settings, TimeHistory* history) {
  return SimulateRealizations(model, feedback, {&inputs}, settings, history)[0];
}

}  // namespace halfcar
