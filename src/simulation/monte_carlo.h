#pragma once
// Monte Carlo validation of an equivalent-linear design (paper §4.2, docs/method.md §7):
// R independent road realizations, each integrated through the nonlinear half car with the
// gains of the converged equivalent-linear model, pooled into rms estimates with their
// sampling uncertainty. Realization i draws its road from seed_seq{seed, i} and results are
// combined in index order, so the numbers do not depend on the thread count.
#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "base/task_executor.h"
#include "simulation/half_car_simulation.h"
#include "simulation/monte_carlo_options.h"
#include "simulation/ride_statistics.h"
#include "simulation/rms_statistics.h"
#include "solver/statistical_linearization.h"

namespace halfcar {

struct MonteCarloProgress {
  int done = 0;
  int total = 0;
  double elapsed = 0;  // [s] wall time
};
using MonteCarloProgressCallback = std::function<void(const MonteCarloProgress&)>;

// Everything of realization 0 worth plotting.
struct FirstRealization {
  TimeHistory history;
  Eigen::VectorXd road_front, road_rear;  // [m] road displacement at t = n dt
  Eigen::MatrixXd inputs;                 // half-step inputs (RealizationInputs::samples)
};

struct MonteCarloResult {
  Eigen::MatrixXd mean_squares;     // R x output::kCount
  RmsStatistics statistics;         // pooled rms, standard error, 95 % interval
  Eigen::MatrixXd ride_samples;     // R x RideColumns::count(): per-realization ride values
  RideStatistics ride;              // pooled ride measures
  SeriesSampling sampling = SeriesSampling::kAuto;  // route used for the road series
  int threads = 1;
  double wall_time = 0;             // [s]
  double simulated_time = 0;        // [s] R * duration
};

// Runs the study. `linear` is SolveEquivalentLinearization(design). `progress` (optional) is
// called from the calling thread about every 0.25 s and at the end; `first` (optional)
// receives the histories of realization 0. Throws SolverError if a realization diverges.
MonteCarloResult RunMonteCarlo(const Design& design, const EquivalentLinearSolution& linear,
                               const MonteCarloOptions& options,
                               const MonteCarloProgressCallback& progress = nullptr,
                               FirstRealization* first = nullptr);

// Realizations as tasks (base/task_executor.h), for spreading them over the ranks of an MPI
// job. Task input: the first realization index i (decimal); the task simulates realizations
// i .. min(i + RealizationsPerBatch, R) - 1 side by side. Output, per realization in turn: its mean squares
// (output::kCount doubles, bytes as in memory), its ride values (RideColumns::count() doubles)
// and the road sampling route used (one byte). Every rank builds the function from the same
// design, solution and options.
TaskFunction MakeRealizationTaskFunction(const Design& design,
                                         const EquivalentLinearSolution& linear,
                                         const MonteCarloOptions& options);

// RunMonteCarlo with the realizations computed by `executor` (running
// MakeRealizationTaskFunction of the same design, solution and options) and pooled in index
// order: the same numbers as RunMonteCarlo. With `first`, realization 0 is simulated here as
// well, for its histories. `threads` in the result is the executor's threads per rank (at
// most R, as in RunMonteCarlo).
MonteCarloResult RunMonteCarlo(const Design& design, const EquivalentLinearSolution& linear,
                               const MonteCarloOptions& options, TaskExecutor& executor,
                               const MonteCarloProgressCallback& progress = nullptr,
                               FirstRealization* first = nullptr);

// What a worker keeps from one realization to the next: the sampled inputs' storage and the
// road sampling's FFT plans and buffers (a few MB that would otherwise be allocated and
// page-faulted in afresh for every realization).
struct RealizationWorkspace {
  SpectralSamplingWorkspace sampling;
  std::array<RealizationInputs, kLanes> inputs;  // one per realization of a batch
};

// One realization (what each worker runs): road, inputs, integration. `workspace` (optional)
// is reused; the result does not depend on it.
RealizationResult RunRealization(const Design& design, const EquivalentLinearSolution& linear,
                                 const MonteCarloOptions& options, int index,
                                 FirstRealization* first = nullptr,
                                 SeriesSampling method = SeriesSampling::kAuto,
                                 SeriesSampling* used = nullptr,
                                 RealizationWorkspace* workspace = nullptr);

// Realizations a worker simulates side by side: kLanes, fewer where their sampled inputs
// (64 B per step each) would pass kBatchInputBytes: 1 beyond about 2e6 steps (2000 s at 1 ms).
// The results do not depend on it.
inline constexpr double kBatchInputBytes = 256.0 * 1024 * 1024;
int RealizationsPerBatch(const MonteCarloOptions& options);

// The most threads RunMonteCarlo keeps busy: one per batch of RealizationsPerBatch (what a
// Monte Carlo point's Task::max_threads is).
int MonteCarloThreadsUsable(const MonteCarloOptions& options);

// Realizations first .. first + count - 1, simulated side by side.
struct RealizationBatch {
  int first = 0, count = 0;
};
// How RunMonteCarlo splits R realizations among `threads` workers that take batches in turn:
// consecutive batches of at most `max_batch`. Where batches of max_batch need more than one
// round of the workers, there are as many rounds (ceil(ceil(R / max_batch) / threads)) of
// batches whose sizes are as equal as possible (the larger ones last). A batch's integration
// costs the same for any count up to kLanes (the lanes run in one SIMD vector), its inputs
// cost per realization: so the busiest worker gets as many batches as before and fewer
// realizations. 20 realizations on 2 threads, batches of 4: 3, 3, 3, 3, 4, 4 (10 per worker,
// not 12 and 8). Within one round the count stays that of batches of max_batch (20 on 8
// threads: 5 of 4; 7 on 2: 3 and 4), since more would only add integrations on threads other
// work can use. Measured only
// on 2 cores; where threads are hyperthreads sharing a core's vector units the extra
// integrations of the smaller batches may cost more than the balance gains. The results do
// not depend on it.
std::vector<RealizationBatch> PlanRealizationBatches(int realizations, int threads, int max_batch);

// Realizations index .. index + count - 1 (count 1 to kLanes) side by side
// (SimulateRealizations): each result the same as RunRealization's. `first` and `used` refer
// to realization `index`. Throws SolverError for the first in order that diverged.
std::vector<RealizationResult> RunRealizations(const Design& design,
                                               const EquivalentLinearSolution& linear,
                                               const MonteCarloOptions& options, int index,
                                               int count, FirstRealization* first = nullptr,
                                               SeriesSampling method = SeriesSampling::kAuto,
                                               SeriesSampling* used = nullptr,
                                               RealizationWorkspace* workspace = nullptr);

}  // namespace halfcar
