// Monte Carlo throughput: seed vehicle, V = 20 m/s, P_d = 2 m, default road (1000 lines,
// 100 Hz) and time step 1 ms. Reported as simulated seconds per wall second on one core
// (counter sim_s_per_s); the parts: road + feedforward sampling, and the RK4 integration.
#include <benchmark/benchmark.h>

#include "simulation/monte_carlo.h"
#include "solver/statistical_linearization.h"
#include "support/seed_vehicle.h"

namespace {

using namespace halfcar;

struct Setup {
  Design design;
  EquivalentLinearSolution linear;
  MonteCarloOptions options;
  Setup() {
    design = testing::SeedDesign();
    // Two seats and bump stops, so that the ride measures run in full.
    design.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
    design.vehicle.front.rattle_space = 0.01;
    design.vehicle.rear.rattle_space = 0.01;
    linear = SolveEquivalentLinearization(design);
    options.duration = 100;
    options.threads = 1;
  }
};

const Setup& Shared() {
  static const Setup s;
  return s;
}

void BM_Realization100s(benchmark::State& state) {
  const Setup& s = Shared();
  // As a Monte Carlo worker runs them: one workspace reused across realizations.
  RealizationWorkspace workspace;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunRealization(s.design, s.linear, s.options, i++, nullptr,
                                            SeriesSampling::kAuto, nullptr, &workspace));
  }
  state.counters["sim_s_per_s"] =
      benchmark::Counter(s.options.duration * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Realization100s)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_InputsOnly100s(benchmark::State& state) {
  const Setup& s = Shared();
  const NonlinearHalfCar model(s.design.vehicle);
  const PreviewFeedforward ff(s.linear.gains, model.road_matrix());
  const double delay = s.design.vehicle.wheelbase() / s.design.road.speed;
  RealizationWorkspace workspace;
  int i = 0;
  for (auto _ : state) {
    std::mt19937_64 rng = RealizationGenerator(1, i++);
    const RoadProfile road(s.design.road, s.options.road, rng);
    BuildRealizationInputs(road, ff, delay, s.options.time_step, s.options.steps(),
                           SeriesSampling::kAuto, workspace.sampling, workspace.inputs[0]);
    benchmark::DoNotOptimize(workspace.inputs[0].samples.data());
  }
}
BENCHMARK(BM_InputsOnly100s)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_IntegrationOnly100s(benchmark::State& state) {
  const Setup& s = Shared();
  const NonlinearHalfCar model(s.design.vehicle);
  const PreviewFeedforward ff(s.linear.gains, model.road_matrix());
  std::mt19937_64 rng = RealizationGenerator(1, 0);
  const RoadProfile road(s.design.road, s.options.road, rng);
  const RealizationInputs in = BuildRealizationInputs(
      road, ff, s.design.vehicle.wheelbase() / s.design.road.speed, s.options.time_step,
      s.options.steps());
  SimulationSettings settings{s.options.steps(), s.options.transient_steps(), Actuator::kActive,
                              s.design.road.speed};
  settings.ride = state.range(0) != 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SimulateRealization(model, s.linear.gains.feedback, in, settings));
  }
}
// Argument 0: the plain integration; 1: with the ride measures (ISO 2631-1 filters, two body
// points, bump-stop and lift-off counting).
BENCHMARK(BM_IntegrationOnly100s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Four realizations side by side, as a Monte Carlo worker runs them (SimulateRealizations), with
// the ride measures; sim_s_per_s counts all four.
void BM_IntegrationOf4SideBySide100s(benchmark::State& state) {
  const Setup& s = Shared();
  const NonlinearHalfCar model(s.design.vehicle);
  const PreviewFeedforward ff(s.linear.gains, model.road_matrix());
  std::vector<RealizationInputs> in;
  for (int i = 0; i < kLanes; ++i) {
    std::mt19937_64 rng = RealizationGenerator(1, static_cast<std::uint64_t>(i));
    const RoadProfile road(s.design.road, s.options.road, rng);
    in.push_back(BuildRealizationInputs(road, ff, s.design.vehicle.wheelbase() / s.design.road.speed,
                                        s.options.time_step, s.options.steps()));
  }
  const SimulationSettings settings{s.options.steps(), s.options.transient_steps(),
                                    Actuator::kActive, s.design.road.speed};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        SimulateRealizations(model, s.linear.gains.feedback, {&in[0], &in[1], &in[2], &in[3]}, settings));
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(
      s.options.duration * kLanes * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IntegrationOf4SideBySide100s)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole Monte Carlo run on one thread: 8 realizations of 100 s, pooled.
void BM_MonteCarlo8x100sOneThread(benchmark::State& state) {
  const Setup& s = Shared();
  MonteCarloOptions options = s.options;
  options.realizations = 8;
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunMonteCarlo(s.design, s.linear, options).statistics.rms(0));
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(
      options.duration * options.realizations * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo8x100sOneThread)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
