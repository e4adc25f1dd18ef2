#include "simulation/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "base/countdown.h"
#include "base/errors.h"

namespace halfcar {

namespace {

// Workspaces kept from one Monte Carlo run to the next: a run's worker threads are new each
// time, and a new workspace page-faults its buffers in afresh (about 35 MB at the defaults,
// 15 % of an 8-realization run). At most one per hardware thread is kept.
class WorkspacePool {
 public:
  std::unique_ptr<RealizationWorkspace> Acquire() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return std::make_unique<RealizationWorkspace>();
    std::unique_ptr<RealizationWorkspace> w = std::move(free_.back());
    free_.pop_back();
    return w;
  }
  void Release(std::unique_ptr<RealizationWorkspace> w) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.size() < std::max(1u, std::thread::hardware_concurrency())) free_.push_back(std::move(w));
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<RealizationWorkspace>> free_;
};

WorkspacePool& Workspaces() {
  // Never destroyed: at exit it would lock mutexes of statics already gone.
  static WorkspacePool* pool = new WorkspacePool;
  return *pool;
}

}  // namespace

int RealizationsPerBatch(const MonteCarloOptions& options) {
  // The sampled inputs, 4 doubles per half step, of every realization of a batch.
  const double bytes_each = 64.0 * static_cast<double>(options.steps());
  const double fit = std::floor(kBatchInputBytes / bytes_each);
  return static_cast<int>(std::clamp(fit, 1.0, static_cast<double>(kLanes)));
}

int MonteCarloThreadsUsable(const MonteCarloOptions& options) {
  const int per_batch = RealizationsPerBatch(options);
  return (std::max(options.realizations, 1) - 1) / per_batch + 1;
}

std::vector<RealizationBatch> PlanRealizationBatches(int realizations, int threads,
                                                    int max_batch) {
  if (realizations < 1 || threads < 1 || max_batch < 1) {
    throw std::invalid_argument("PlanRealizationBatches: realizations, threads and max_batch >= 1");
  }
  const long full = (realizations - 1L) / max_batch + 1;  // batches of max_batch
  const long rounds = (full - 1) / threads + 1;           // per worker
  // One round: the idle threads stay free for other work (side-by-side Monte Carlo points),
  // and smaller batches would only add integrations.
  const int count = rounds == 1 ? static_cast<int>(full)
                                : static_cast<int>(std::min<long>(realizations, rounds * threads));
  std::vector<RealizationBatch> plan(static_cast<size_t>(count));
  int first = 0;
  for (int b = 0; b < count; ++b) {
    // The last R mod count batches take one more: the first also records realization 0's
    // histories when asked.
    const int size = realizations / count + (b >= count - realizations % count ? 1 : 0);
    plan[static_cast<size_t>(b)] = {first, size};
    first += size;
  }
  return plan;
}

std::vector<RealizationResult> RunRealizations(const Design& design,
                                               const EquivalentLinearSolution& linear,
                                               const MonteCarloOptions& options, int index,
                                               int count, FirstRealization* first,
                                               SeriesSampling method, SeriesSampling* used,
                                               RealizationWorkspace* workspace) {
  if (count < 1 || count > kLanes) {
    throw std::invalid_argument("RunRealizations: 1 to " + std::to_string(kLanes) + " realizations");
  }
  RealizationWorkspace local;
  RealizationWorkspace& w = workspace ? *workspace : local;
  const NonlinearHalfCar model(design.vehicle);
  const PreviewFeedforward feedforward(linear.gains, model.road_matrix());
  const double delay = design.vehicle.wheelbase() / design.road.speed;
  const int steps = options.steps();
  std::vector<const RealizationInputs*> inputs;
  std::optional<RoadProfile> first_road;
  for (int l = 0; l < count; ++l) {
    std::mt19937_64 rng =
        RealizationGenerator(options.seed, static_cast<std::uint64_t>(index + l));
    const RoadProfile road(design.road, options.road, rng);
    RealizationInputs& in = w.inputs[static_cast<size_t>(l)];
    BuildRealizationInputs(road, feedforward, delay, options.time_step, steps, method,
                           w.sampling, in);
    if (l == 0 && used) *used = in.sampling;
    if (l == 0 && first) first_road = road;
    inputs.push_back(&in);
  }
  const SimulationSettings settings{steps, options.transient_steps(), options.actuator,
                                    design.road.speed};
  std::vector<RealizationResult> r =
      SimulateRealizations(model, linear.gains.feedback, inputs, settings,
                           first ? &first->history : nullptr);
  if (first) {
    Eigen::MatrixXcd coef(first_road->frequency().size(), 2);
    coef.col(0) = first_road->DisplacementCoefficients(0.0);
    coef.col(1) = first_road->DisplacementCoefficients(delay);
    const Eigen::MatrixXd h =
        SampleSpectralSeries(first_road->Series(coef), 0.0, options.time_step, steps + 1);
    first->road_front = h.col(0);
    first->road_rear = h.col(1);
    first->inputs = inputs[0]->samples;
  }
  return r;
}

RealizationResult RunRealization(const Design& design, const EquivalentLinearSolution& linear,
                                 const MonteCarloOptions& options, int index,
                                 FirstRealization* first, SeriesSampling method,
                                 SeriesSampling* used, RealizationWorkspace* workspace) {
  return RunRealizations(design, linear, options, index, 1, first, method, used, workspace)[0];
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
  std::atomic<int> next{0};
  Countdown done(R);
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  SeriesSampling sampling = SeriesSampling::kAuto;

  // Realizations up to kLanes at a time, side by side in SIMD lanes (SimulateRealizations):
  // each one's numbers are the same in any batch, so the thread count does not change them.
  const std::vector<RealizationBatch> plan =
      PlanRealizationBatches(R, threads, RealizationsPerBatch(options));
  auto worker = [&]() {
    std::unique_ptr<RealizationWorkspace> leased = Workspaces().Acquire();
    RealizationWorkspace& workspace = *leased;
    struct Return {
      std::unique_ptr<RealizationWorkspace>& w;
      ~Return() { Workspaces().Release(std::move(w)); }
    } give_back{leased};
    for (;;) {
      const int b = next.fetch_add(1);
      if (b >= static_cast<int>(plan.size()) || failed.load()) return;
      const int i = plan[static_cast<size_t>(b)].first;
      const int count = plan[static_cast<size_t>(b)].count;
      try {
        std::vector<RealizationResult> batch =
            RunRealizations(design, linear, options, i, count, i == 0 ? first : nullptr,
                            SeriesSampling::kAuto, i == 0 ? &sampling : nullptr, &workspace);
        for (int l = 0; l < count; ++l) per[static_cast<size_t>(i + l)] = std::move(batch[static_cast<size_t>(l)]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        done.Stop();
        return;
      }
      done.Add(count);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  auto elapsed = [&]() { return std::chrono::duration<double>(Clock::now() - start).count(); };
  if (progress) {
    // Woken when the run is over: a plain sleep of 250 ms between checks made every run with
    // progress last a multiple of 250 ms (`halfcar simulate` of 8 or 16 x 100 s: 0.25 s).
    done.Wait(std::chrono::milliseconds(250), [&](int n) { progress({n, R, elapsed()}); });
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

// Realizations a task starting at `index` simulates.
int TaskRealizations(const MonteCarloOptions& options, int index) {
  return std::min(RealizationsPerBatch(options), options.realizations - index);
}

// Collects the realizations' mean squares by index.
class RealizationSink final : public TaskSink {
 public:
  RealizationSink(Eigen::MatrixXd& mean_squares, Eigen::MatrixXd& ride,
                  std::vector<TaskOutcome>& failures, SeriesSampling& sampling,
                  const std::vector<int>& indices, const MonteCarloOptions& options,
                  Countdown& done)
      : mean_squares_(mean_squares), ride_(ride), failures_(failures), sampling_(sampling),
        indices_(indices), options_(options), done_(done) {}

  void Deliver(size_t task, TaskOutcome outcome) override {
    const int first = indices_[task], count = TaskRealizations(options_, first);
    const size_t bytes = sizeof(double) * output::kCount;
    const size_t ride_bytes = sizeof(double) * static_cast<size_t>(ride_.cols());
    const size_t each = bytes + ride_bytes + 1;
    if (outcome.ok() && outcome.output.size() == each * static_cast<size_t>(count)) {
      for (int l = 0; l < count; ++l) {
        const char* part = outcome.output.data() + each * static_cast<size_t>(l);
        const int i = first + l;
        Eigen::VectorXd row(output::kCount), ride(ride_.cols());
        std::memcpy(row.data(), part, bytes);
        std::memcpy(ride.data(), part + bytes, ride_bytes);
        mean_squares_.row(i) = row.transpose();
        ride_.row(i) = ride.transpose();
        if (i == 0) sampling_ = static_cast<SeriesSampling>(part[bytes + ride_bytes]);
      }
    } else {
      if (outcome.ok()) {
        outcome.failure = TaskFailure::kOther;
        outcome.reason = "realizations from " + std::to_string(first) + ": malformed result";
      }
      failures_[static_cast<size_t>(first)] = std::move(outcome);
    }
    done_.Add(count);
  }

 private:
  Eigen::MatrixXd& mean_squares_;
  Eigen::MatrixXd& ride_;
  std::vector<TaskOutcome>& failures_;
  SeriesSampling& sampling_;
  const std::vector<int>& indices_;
  const MonteCarloOptions& options_;
  Countdown& done_;
};

}  // namespace

TaskFunction MakeRealizationTaskFunction(const Design& design,
                                         const EquivalentLinearSolution& linear,
                                         const MonteCarloOptions& options) {
  CheckOptions(options);
  return [design, linear, options](const Task& task, int) {
    // Each thread keeps its buffers and FFT plans from one batch to the next.
    thread_local RealizationWorkspace workspace;
    TaskOutcome outcome;
    try {
      const int index = std::stoi(task.input);
      if (index < 0 || index >= options.realizations) {
        throw std::invalid_argument("realization index " + task.input + " out of range");
      }
      SeriesSampling used = SeriesSampling::kAuto;
      const std::vector<RealizationResult> batch =
          RunRealizations(design, linear, options, index, TaskRealizations(options, index),
                          nullptr, SeriesSampling::kAuto, &used, &workspace);
      for (const RealizationResult& r : batch) {
        outcome.output.append(reinterpret_cast<const char*>(r.mean_square.data()),
                              sizeof(double) * output::kCount);
        outcome.output.append(reinterpret_cast<const char*>(r.ride.data()),
                              sizeof(double) * static_cast<size_t>(r.ride.size()));
        outcome.output.push_back(static_cast<char>(used));
      }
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
  Countdown done(R);

  // Realization 0 with histories runs here, next to the batch of the others.
  std::vector<int> indices;  // first realization of each task
  for (int i = first ? 1 : 0; i < R; i += RealizationsPerBatch(options)) indices.push_back(i);
  std::vector<Task> tasks;
  for (int i : indices) tasks.push_back({0, 1, std::to_string(i), {}});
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
      done.Add(1);
    });
  }
  RealizationSink sink(result.mean_squares, result.ride_samples, failures, sampling, indices,
                       options, done);
  std::exception_ptr batch_error;
  std::thread batch([&] {
    try {
      executor.Run(tasks, sink);
    } catch (...) {
      batch_error = std::current_exception();
      done.Stop();  // its realizations will not all be delivered
    }
  });
  auto elapsed = [&]() { return std::chrono::duration<double>(Clock::now() - start).count(); };
  if (progress) {
    // The batch ends when every realization has been delivered (or the executor failed).
    done.Wait(std::chrono::milliseconds(250), [&](int n) { progress({n, R, elapsed()}); });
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
