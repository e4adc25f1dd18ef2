#include "simulation/monte_carlo.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "base/errors.h"

namespace halfcar {

RealizationResult RunRealization(const Design& design, const EquivalentLinearSolution& linear,
                                 const MonteCarloOptions& options, int index,
                                 FirstRealization* first, SeriesSampling method,
                                 SeriesSampling* used, RealizationWorkspace* workspace) {
  RealizationWorkspace local;
  RealizationWorkspace& w = workspace ? *workspace : local;
  std::mt19937_64 rng = RealizationGenerator(options.seed, static_cast<std::uint64_t>(index));
  const RoadProfile road(design.road, options.road, rng);
  const NonlinearHalfCar model(design.vehicle);
  const PreviewFeedforward feedforward(linear.gains, model.road_matrix());
  const double delay = design.vehicle.wheelbase() / design.road.speed;
  const int steps = options.steps();
  BuildRealizationInputs(road, feedforward, delay, options.time_step, steps, method, w.sampling,
                         w.inputs);
  const RealizationInputs& inputs = w.inputs;
  if (used) *used = inputs.sampling;
  const SimulationSettings settings{steps, options.transient_steps(), options.actuator};
  if (first == nullptr) return SimulateRealization(model, linear.gains.feedback, inputs, settings);
  RealizationResult r =
      SimulateRealization(model, linear.gains.feedback, inputs, settings, &first->history);
  Eigen::MatrixXcd coef(road.frequency().size(), 2);
  coef.col(0) = road.DisplacementCoefficients(0.0);
  coef.col(1) = road.DisplacementCoefficients(delay);
  const Eigen::MatrixXd h =
      SampleSpectralSeries(road.Series(coef), 0.0, options.time_step, steps + 1);
  first->road_front = h.col(0);
  first->road_rear = h.col(1);
  first->inputs = inputs.samples;
  return r;
}

MonteCarloResult RunMonteCarlo(const Design& design, const EquivalentLinearSolution& linear,
                               const MonteCarloOptions& options,
                               const MonteCarloProgressCallback& progress,
                               FirstRealization* first) {
  if (std::string why; !options.IsValid(&why)) {
    throw std::invalid_argument("MonteCarloOptions: " + why);
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int R = options.realizations;
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, R));

  MonteCarloResult result;
  result.threads = threads;
  result.mean_squares.resize(R, output::kCount);
  std::vector<RealizationResult> per(R);
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  SeriesSampling sampling = SeriesSampling::kAuto;

  auto worker = [&]() {
    RealizationWorkspace workspace;
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= R || failed.load()) return;
      try {
        per[i] = RunRealization(design, linear, options, i, i == 0 ? first : nullptr,
                                SeriesSampling::kAuto, i == 0 ? &sampling : nullptr, &workspace);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  auto elapsed = [&]() { return std::chrono::duration<double>(Clock::now() - start).count(); };
  if (progress) {
    while (done.load() < R && !failed.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      progress({done.load(), R, elapsed()});
    }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (int i = 0; i < R; ++i) result.mean_squares.row(i) = per[i].mean_square.transpose();
  result.statistics = PoolRms(result.mean_squares);
  result.sampling = sampling;
  result.wall_time = elapsed();
  result.simulated_time = R * options.duration;
  if (progress) progress({R, R, result.wall_time});
  return result;
}

}  // namespace halfcar
