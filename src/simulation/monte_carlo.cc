#include "simulation/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cstring>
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
  const SimulationSettings settings{steps, options.transient_steps(), options.actuator,
                                    design.road.speed};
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
  const RideColumns columns{static_cast<int>(design.vehicle.points.size())};
  result.ride_samples.resize(R, columns.count());
  for (int i = 0; i < R; ++i) {
    result.mean_squares.row(i) = per[i].mean_square.transpose();
    result.ride_samples.row(i) = per[i].ride.transpose();
  }
  result.statistics = PoolRms(result.mean_squares);
  result.ride = PoolRide(result.ride_samples, columns);
  result.sampling = sampling;
  result.wall_time = elapsed();
  result.simulated_time = R * options.duration;
  if (progress) progress({R, R, result.wall_time});
  return result;
}

namespace {

void CheckOptions(const MonteCarloOptions& options) {
  if (std::string why; !options.IsValid(&why)) {
    throw std::invalid_argument("MonteCarloOptions: " + why);
  }
}

// Collects the realizations' mean squares by index.
class RealizationSink final : public TaskSink {
 public:
  RealizationSink(Eigen::MatrixXd& mean_squares, Eigen::MatrixXd& ride,
                  std::vector<TaskOutcome>& failures, SeriesSampling& sampling,
                  const std::vector<int>& indices, std::atomic<int>& done)
      : mean_squares_(mean_squares), ride_(ride), failures_(failures), sampling_(sampling),
        indices_(indices), done_(done) {}

  void Deliver(size_t task, TaskOutcome outcome) override {
    const int i = indices_[task];
    const size_t bytes = sizeof(double) * output::kCount;
    const size_t ride_bytes = sizeof(double) * static_cast<size_t>(ride_.cols());
    if (outcome.ok() && outcome.output.size() == bytes + ride_bytes + 1) {
      Eigen::VectorXd row(output::kCount), ride(ride_.cols());
      std::memcpy(row.data(), outcome.output.data(), bytes);
      std::memcpy(ride.data(), outcome.output.data() + bytes, ride_bytes);
      mean_squares_.row(i) = row.transpose();
      ride_.row(i) = ride.transpose();
      if (i == 0) sampling_ = static_cast<SeriesSampling>(outcome.output[bytes + ride_bytes]);
    } else {
      if (outcome.ok()) {
        outcome.failure = TaskFailure::kOther;
        outcome.reason = "realization " + std::to_string(i) + ": malformed result";
      }
      failures_[static_cast<size_t>(i)] = std::move(outcome);
    }
    ++done_;
  }

 private:
  Eigen::MatrixXd& mean_squares_;
  Eigen::MatrixXd& ride_;
  std::vector<TaskOutcome>& failures_;
  SeriesSampling& sampling_;
  const std::vector<int>& indices_;
  std::atomic<int>& done_;
};

}  // namespace

TaskFunction MakeRealizationTaskFunction(const Design& design,
                                         const EquivalentLinearSolution& linear,
                                         const MonteCarloOptions& options) {
  CheckOptions(options);
  return [design, linear, options](const Task& task, int) {
    // Each thread keeps its buffers and FFT plans from one realization to the next.
    thread_local RealizationWorkspace workspace;
    TaskOutcome outcome;
    try {
      const int index = std::stoi(task.input);
      SeriesSampling used = SeriesSampling::kAuto;
      const RealizationResult r = RunRealization(design, linear, options, index, nullptr,
                                                 SeriesSampling::kAuto, &used, &workspace);
      outcome.output.assign(reinterpret_cast<const char*>(r.mean_square.data()),
                            sizeof(double) * output::kCount);
      outcome.output.append(reinterpret_cast<const char*>(r.ride.data()),
                            sizeof(double) * static_cast<size_t>(r.ride.size()));
      outcome.output.push_back(static_cast<char>(used));
    } catch (const SolverError& e) {
      outcome.failure = TaskFailure::kSolver;
      outcome.reason = e.what();
    }
    return outcome;
  };
}

MonteCarloResult RunMonteCarlo(const Design& design, const EquivalentLinearSolution& linear,
                               const MonteCarloOptions& options, TaskExecutor& executor,
                               const MonteCarloProgressCallback& progress,
                               FirstRealization* first) {
  CheckOptions(options);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int R = options.realizations;
  MonteCarloResult result;
  result.threads = std::max(1, std::min(executor.threads_per_rank(), R));
  result.mean_squares.resize(R, output::kCount);
  const RideColumns columns{static_cast<int>(design.vehicle.points.size())};
  result.ride_samples.resize(R, columns.count());
  SeriesSampling sampling = SeriesSampling::kAuto;
  std::vector<TaskOutcome> failures(static_cast<size_t>(R));
  std::atomic<int> done{0};

  // Realization 0 with histories runs here, next to the batch of the others.
  std::vector<int> indices;
  for (int i = first ? 1 : 0; i < R; ++i) indices.push_back(i);
  std::vector<Task> tasks;
  for (int i : indices) tasks.push_back({0, false, std::to_string(i), {}});
  std::exception_ptr first_error;
  std::thread first_thread;
  if (first) {
    first_thread = std::thread([&] {
      try {
        const RealizationResult r =
            RunRealization(design, linear, options, 0, first, SeriesSampling::kAuto, &sampling);
        result.mean_squares.row(0) = r.mean_square.transpose();
        result.ride_samples.row(0) = r.ride.transpose();
      } catch (...) {
        first_error = std::current_exception();
      }
      ++done;
    });
  }
  RealizationSink sink(result.mean_squares, result.ride_samples, failures, sampling, indices,
                       done);
  std::exception_ptr batch_error;
  std::thread batch([&] {
    try {
      executor.Run(tasks, sink);
    } catch (...) {
      batch_error = std::current_exception();
    }
  });
  auto elapsed = [&]() { return std::chrono::duration<double>(Clock::now() - start).count(); };
  if (progress) {
    // The batch ends when every realization has been delivered.
    while (done.load() < R) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      progress({done.load(), R, elapsed()});
    }
  }
  batch.join();
  if (first_thread.joinable()) first_thread.join();
  if (first_error) std::rethrow_exception(first_error);
  if (batch_error) std::rethrow_exception(batch_error);
  // As in RunMonteCarlo: the lowest-numbered diverged realization is the error.
  for (const TaskOutcome& f : failures) {
    if (f.failure == TaskFailure::kSolver) throw SolverError(f.reason);
    if (f.failure != TaskFailure::kNone) throw std::runtime_error(f.reason);
  }
  result.statistics = PoolRms(result.mean_squares);
  result.ride = PoolRide(result.ride_samples, columns);
  result.sampling = sampling;
  result.wall_time = elapsed();
  result.simulated_time = R * options.duration;
  if (progress) progress({R, R, result.wall_time});
  return result;
}

}  // namespace halfcar
