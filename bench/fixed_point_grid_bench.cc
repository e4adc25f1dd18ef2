// The fixed point's methods over a grid of 270 designs: Bouc–Wen beta = gamma in
// {0.5, 5, 50, 200, 1000} 1/m^n, n in {1, 2, 3}, roughness in {1e-6, 1e-5, 1e-4} m, speed in
// {5, 20, 40} m/s, passive and preview LQR, on the seed vehicle. Counters: designs converged,
// failed, mean and worst iterations over the converged ones; time per design.
#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include "base/errors.h"
#include "solver/statistical_linearization.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

std::vector<Design> Grid() {
  std::vector<Design> designs;
  for (double bw : {0.5, 5.0, 50.0, 200.0, 1000.0}) {
    for (double n : {1.0, 2.0, 3.0}) {
      for (double c : {1e-6, 1e-5, 1e-4}) {
        for (double v : {5.0, 20.0, 40.0}) {
          for (ControlLaw law : {ControlLaw::kPassive, ControlLaw::kPreviewLqr}) {
            Design d = testing::SeedDesign();
            for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
              a->bouc_wen.beta = a->bouc_wen.gamma = bw;
              a->bouc_wen.n = n;
            }
            d.road.roughness = c;
            d.road.speed = v;
            d.control.law = law;
            designs.push_back(d);
          }
        }
      }
    }
  }
  return designs;
}

void BM_FixedPointGrid(benchmark::State& state) {
  const std::vector<Design> designs = Grid();
  LinearizationOptions options;
  options.method = static_cast<LinearizationOptions::Method>(state.range(0));
  int converged = 0, failed = 0, worst = 0;
  long iterations = 0;
  for (auto _ : state) {
    converged = failed = worst = 0;
    iterations = 0;
    for (const Design& d : designs) {
      try {
        const EquivalentLinearSolution s = SolveEquivalentLinearization(d, options);
        ++converged;
        iterations += s.iterations;
        worst = std::max(worst, s.iterations);
      } catch (const SolverError&) {
        ++failed;
      }
    }
  }
  state.counters["designs"] = static_cast<double>(designs.size());
  state.counters["converged"] = converged;
  state.counters["failed"] = failed;
  state.counters["mean_iterations"] = converged ? static_cast<double>(iterations) / converged : 0;
  state.counters["worst_iterations"] = worst;
  state.counters["us_per_design"] = benchmark::Counter(
      static_cast<double>(designs.size()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(ToString(options.method));
}
BENCHMARK(BM_FixedPointGrid)
    ->Arg(static_cast<int>(LinearizationOptions::Method::kAnderson))
    ->Arg(static_cast<int>(LinearizationOptions::Method::kNewton))
    ->Arg(static_cast<int>(LinearizationOptions::Method::kDamped))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace halfcar

BENCHMARK_MAIN();
