// Fitting 3 loops of 2,000 samples each from the default initial guess (grid initializer),
// 1 % force noise, and its grid initializer alone. Counters of the fit: Ceres iterations of the best start and of all
// starts.
#include <benchmark/benchmark.h>

#include "fitting/bouc_wen_fit.h"
#include "fitting/initial_guess.h"
#include "fitting/synthetic_loops.h"

namespace {

using namespace halfcar;

std::vector<LoopData> ExampleLoops() {
  SharedVector p{};
  p[fit_parameter::kStiffness] = 20000; p[fit_parameter::kAlpha] = 0.6; p[fit_parameter::kDamping] = 800; p[fit_parameter::kA] = 1;
  p[fit_parameter::kBeta] = 700; p[fit_parameter::kGamma] = 2100; p[fit_parameter::kN] = 1.5; p[fit_parameter::kForceOffset] = 15;
  std::vector<LoopData> loops;
  const double amplitude[3] = {0.005, 0.010, 0.020}, frequency[3] = {0.5, 1.0, 2.0};
  for (int l = 0; l < 3; ++l) {
    SyntheticLoopSpec spec;
    spec.amplitude = amplitude[l]; spec.frequency = frequency[l]; spec.cycles = 3;
    spec.samples = 2000; spec.force_noise = 0.01; spec.seed = 101 + l;
    loops.push_back(SimulateLoop(p, spec));
  }
  return loops;
}

void BM_FitThreeLoops(benchmark::State& state) {
  const std::vector<LoopData> loops = ExampleLoops();
  FitOptions options;
  options.starts = static_cast<int>(state.range(0));
  FitResult result;
  for (auto _ : state) {
    result = FitBoucWen(loops, options);
    benchmark::DoNotOptimize(result.parameters);
  }
  state.counters["iterations"] = result.iterations;
  state.counters["total_iterations"] = result.total_iterations;
  state.counters["converged"] = result.converged;
  state.counters["stiffness"] = result.parameters[fit_parameter::kStiffness];
  state.counters["n"] = result.parameters[fit_parameter::kN];
}
BENCHMARK(BM_FitThreeLoops)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->Iterations(3)->Repetitions(3)->ReportAggregatesOnly(true);

// The grid initializer alone (90 shapes, each an integration of z along the three loops and a
// linear least-squares fit of the rest), on the machine's threads as in a fit.
void BM_GridInitialGuesses(benchmark::State& state) {
  const std::vector<LoopData> loops = ExampleLoops();
  const FitOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(GridInitialGuesses(loops, options, 2));
  }
}
BENCHMARK(BM_GridInitialGuesses)->Unit(benchmark::kMillisecond)->UseRealTime()
    ->Iterations(5)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
