// Speed of the inner evaluation (`halfcar evaluate` of studies/seed_vehicle.json) and of
// its parts: Riccati solves cold (Schur, eigenvectors) and warm (Newton–Kleinman, chord),
// the closed loop's modal decomposition, a modal Lyapunov solve, the spectral response; and
// a slice of the reliability campaign, where the hard designs dominate.
#include <string>
#include <vector>

#include <Eigen/LU>
#include <benchmark/benchmark.h>

#include "base/errors.h"
#include "control/preview_lqr.h"
#include "numerics/modal_decomposition.h"
#include "response/half_car_response.h"
#include "response/ride_metrics.h"
#include "response/step_response.h"
#include "solver/design_evaluation.h"
#include "solver/sensitivity.h"
#include "solver/statistical_linearization.h"
#include "support/design_campaign.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

using testing::SeedDesign;

void BM_EvaluateSeedVehicle(benchmark::State& state) {
  const Design d = SeedDesign();
  LinearizationOptions options;
  using M = LinearizationOptions::Method;
  const M methods[] = {M::kAnderson, M::kDamped, M::kNewton};
  options.method = methods[state.range(0)];
  int iterations = 0;
  for (auto _ : state) {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d, options);
    iterations = s.iterations;
    benchmark::DoNotOptimize(s.response.front.tyre_deflection);
  }
  state.counters["fixed_point_iterations"] = iterations;
  state.counters["us_per_iteration"] = benchmark::Counter(
      iterations * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(ToString(options.method));
}
BENCHMARK(BM_EvaluateSeedVehicle)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The controller that weighs the body's accelerations (heave 0.03 s^4/m^2, pitch 0.01
// s^4/rad^2): the cross-term CARE folded into the standard one, a non-diagonal R. Against
// BM_EvaluateSeedVehicle/0 in the same run.
void BM_EvaluateAccelerationWeighted(benchmark::State& state) {
  Design d = SeedDesign();
  d.control.body = {3e-2, 1e-2};
  int iterations = 0;
  for (auto _ : state) {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
    iterations = s.iterations;
    benchmark::DoNotOptimize(s.response.heave_acceleration);
  }
  state.counters["fixed_point_iterations"] = iterations;
}
BENCHMARK(BM_EvaluateAccelerationWeighted)->Unit(benchmark::kMicrosecond);

// Evaluate with the ride measures (two seats, bump stops; ISO 2631-1 weighted accelerations
// by the augmented spectral route), against BM_EvaluateSeedVehicle/0 in the same run.
void BM_EvaluateWithRideMetrics(benchmark::State& state) {
  Design d = SeedDesign();
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  d.vehicle.front.rattle_space = 0.01;
  d.vehicle.rear.rattle_space = 0.01;
  for (auto _ : state) {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
    const RideMetrics ride =
        ComputeRideMetrics(d.vehicle, d.road, s.model, s.gains, s.response, &s.closed_loop);
    benchmark::DoNotOptimize(ride.points[0].total_value);
  }
}
BENCHMARK(BM_EvaluateWithRideMetrics)->Unit(benchmark::kMicrosecond);

// The solver call a study makes per design (EvaluateDesign: the fixed point, the weighted
// responses and every output's value), over the 231 designs of the default study's sweep
// (studies/seed_paper.json: 11 speeds x 21 preview distances); time per iteration is for all
// 231. bench/study_bench's BM_SeedPaperSweepOneThread runs the same designs as a study.
void BM_EvaluateStudyDesign(benchmark::State& state) {
  std::vector<Design> designs;
  for (int v = 0; v <= 10; ++v) {
    for (int p = 0; p <= 20; ++p) {
      Design d = SeedDesign();
      d.road.speed = 5.0 + 2.5 * v;
      d.control.preview_distance = 0.25 * p;
      designs.push_back(d);
    }
  }
  for (auto _ : state) {
    for (const Design& d : designs) benchmark::DoNotOptimize(EvaluateDesign(d, {}).values[0]);
  }
  state.counters["us_per_design"] = benchmark::Counter(
      static_cast<double>(designs.size()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EvaluateStudyDesign)->Unit(benchmark::kMillisecond);

// The ride measures alone, at the converged solution.
void BM_RideMetrics(benchmark::State& state) {
  Design d = SeedDesign();
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ComputeRideMetrics(d.vehicle, d.road, s.model, s.gains, s.response, &s.closed_loop).cg.total_value);
  }
}
BENCHMARK(BM_RideMetrics)->Unit(benchmark::kMicrosecond);

// Value plus the exact gradient with respect to 10 parameters (the design fields a
// study typically varies), against BM_EvaluateSeedVehicle/0 in the same run.
void BM_EvaluateWithGradient10(benchmark::State& state) {
  const Design d = SeedDesign();
  using F = DesignField;
  const std::vector<DesignParameter> parameters = {
      {F::kDamping, 0},          {F::kDamping, 1},
      {F::kStiffness, 0},        {F::kStiffness, 1},
      {F::kWeightTyreDeflection, 0}, {F::kWeightTyreDeflection, 1},
      {F::kWeightSuspensionStroke, 0}, {F::kWeightSuspensionStroke, 1},
      {F::kPreviewDistance, 0},  {F::kSpeed, 0}};
  for (auto _ : state) {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
    benchmark::DoNotOptimize(ComputeDesignSensitivity(d, s, parameters).rms(0, 0));
  }
}
BENCHMARK(BM_EvaluateWithGradient10)->Unit(benchmark::kMicrosecond);

// A design with the ride measures' every part: two seats, bump stops, a 2.5 h exposure.
Design RideDesign() {
  Design d = SeedDesign();
  d.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  d.vehicle.front.rattle_space = 0.01;
  d.vehicle.rear.rattle_space = 0.01;
  return d;
}

// The 10 fields a passive-and-weights study varies.
std::vector<DesignParameter> TenFields() {
  using F = DesignField;
  return {{F::kDamping, 0},       {F::kDamping, 1},
          {F::kStiffness, 0},     {F::kStiffness, 1},
          {F::kWeightTyreDeflection, 0}, {F::kWeightTyreDeflection, 1},
          {F::kWeightSuspensionStroke, 0}, {F::kWeightSuspensionStroke, 1},
          {F::kPreviewDistance, 0}, {F::kSpeed, 0}};
}

// The study's call without derivatives (EvaluateDesign: every output's value, the ride
// measures included): the reference of the three below, in the same run.
void BM_EvaluateDesignRide(benchmark::State& state) {
  const Design d = RideDesign();
  for (auto _ : state) benchmark::DoNotOptimize(EvaluateDesign(d, {}).values[0]);
}
BENCHMARK(BM_EvaluateDesignRide)->Unit(benchmark::kMicrosecond);

// The same with the derivatives of every differentiable output along the 10 fields (the
// forward pass, W's tangent included): what `halfcar evaluate --gradient` gives.
void BM_EvaluateDesignRideGradient10(benchmark::State& state) {
  const Design d = RideDesign();
  const std::vector<DesignParameter> p = TenFields();
  for (auto _ : state) benchmark::DoNotOptimize(EvaluateDesign(d, {}, p).gradient(0, 0));
}
BENCHMARK(BM_EvaluateDesignRideGradient10)->Unit(benchmark::kMicrosecond);

// The same for the outputs a study reads: Arg(0) the ISO comfort front's two (the driver's
// total value, the front dynamic load coefficient), Arg(1) a constrained comfort optimum's
// four (+ the rear coefficient and the front exceedance probability), Arg(2) the paper's
// front's two rms values (heave acceleration, front tyre deflection), which do not read the
// weighted covariance. The reduced route.
void BM_EvaluateDesignRideGradient10Of(benchmark::State& state) {
  const Design d = RideDesign();
  const std::vector<DesignParameter> p = TenFields();
  std::vector<std::string> outputs = {"/comfort/driver/total_value",
                                      "/road_holding/front/dynamic_load_coefficient"};
  if (state.range(0) == 1) {
    outputs.push_back("/road_holding/rear/dynamic_load_coefficient");
    outputs.push_back("/working_space/front/exceedance_probability");
  }
  if (state.range(0) == 2) outputs = {"/rms/body/heave_acceleration", "/rms/front/tyre_deflection"};
  for (auto _ : state) benchmark::DoNotOptimize(EvaluateDesign(d, {}, p, outputs).gradient(0, 0));
  state.counters["outputs"] = static_cast<double>(outputs.size());
}
BENCHMARK(BM_EvaluateDesignRideGradient10Of)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The reduced gradient alone, at the converged ride design, along the 10 fields, by each
// route: Arg(0) the route (0 forward, 1 adjoint), Arg(1) the seeds (1..8), Arg(2) whether
// they read the weighted covariance W (0: rms seeds only). What CheaperRoute weighs.
void BM_ReducedSensitivity(benchmark::State& state) {
  const Design d = RideDesign();
  const std::vector<DesignParameter> p = TenFields();
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  std::vector<CovarianceSeed> seeds(static_cast<size_t>(state.range(1)));
  for (size_t k = 0; k < seeds.size(); ++k) {
    const int row = static_cast<int>(k) % output::kCount;
    seeds[k].covariance(row, row) = 1.0;
    if (state.range(2) == 1) seeds[k].weighted_covariance(k % 3, k % 3) = 1.0;
  }
  ReducedSensitivityOptions o;
  o.route = state.range(0) == 0 ? SensitivityRoute::kForward : SensitivityRoute::kAdjoint;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeReducedSensitivity(d, s, p, seeds, o).gradient(0, 0));
  state.SetLabel(ToString(o.route));
}
BENCHMARK(BM_ReducedSensitivity)
    ->ArgsProduct({{0, 1}, {1, 2, 4, 8}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The sensitivity pass alone, at the converged solution.
void BM_Sensitivity10(benchmark::State& state) {
  const Design d = SeedDesign();
  using F = DesignField;
  const std::vector<DesignParameter> parameters = {
      {F::kDamping, 0},          {F::kDamping, 1},
      {F::kStiffness, 0},        {F::kStiffness, 1},
      {F::kWeightTyreDeflection, 0}, {F::kWeightTyreDeflection, 1},
      {F::kWeightSuspensionStroke, 0}, {F::kWeightSuspensionStroke, 1},
      {F::kPreviewDistance, 0},  {F::kSpeed, 0}};
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ComputeDesignSensitivity(d, s, parameters).rms(0, 0));
  }
}
BENCHMARK(BM_Sensitivity10)->Unit(benchmark::kMicrosecond);

void BM_EvaluateLongPreviewLowSpeed(benchmark::State& state) {
  Design d = SeedDesign();
  d.road.speed = 5;
  d.control.preview_distance = 10;
  for (auto _ : state) benchmark::DoNotOptimize(SolveEquivalentLinearization(d).iterations);
}
BENCHMARK(BM_EvaluateLongPreviewLowSpeed)->Unit(benchmark::kMicrosecond);

// The first 200 designs of the reliability campaign (docs/method.md §11): the mix of easy
// designs and those that need globalized Newton or the roughness continuation, which take most
// of a campaign's time. Time per iteration is for all 200; the counters are per design.
void BM_EvaluateCampaignSlice(benchmark::State& state) {
  std::vector<Design> designs;
  for (int i = 0; i < 200; ++i) designs.push_back(testing::CampaignDesign(testing::kCampaignSeed, i));
  long iterations = 0, jacobians = 0, solved = 0;
  for (auto _ : state) {
    iterations = jacobians = solved = 0;
    for (const Design& d : designs) {
      try {
        const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
        iterations += s.iterations;
        jacobians += s.jacobian_evaluations;
        ++solved;
      } catch (const SolverError&) {
      }
    }
  }
  state.counters["solved"] = static_cast<double>(solved);
  state.counters["map_evaluations_per_design"] = static_cast<double>(iterations) / 200.0;
  state.counters["jacobians_per_design"] = static_cast<double>(jacobians) / 200.0;
}
BENCHMARK(BM_EvaluateCampaignSlice)->Unit(benchmark::kMillisecond);

struct Parts {
  Design d = SeedDesign();
  LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  Eigen::MatrixXd Q = LqrStateWeight(d.control), R = LqrControlWeight(d.control);
};

void BM_CareSchur(benchmark::State& state) {
  Parts p;
  for (auto _ : state) benchmark::DoNotOptimize(CareBySchur(p.m.A, p.m.G, p.Q, p.R).S(0, 0));
}
BENCHMARK(BM_CareSchur)->Unit(benchmark::kMicrosecond);

void BM_CareWarmNewton(benchmark::State& state) {
  Parts p;
  const Eigen::MatrixXd S0 = CareBySchur(p.m.A, p.m.G, p.Q, p.R).S;
  const LinearHalfCar next = BuildLinearHalfCar(p.d.vehicle, {1.4951, -0.0911}, {1.4962, -0.0874});
  for (auto _ : state) benchmark::DoNotOptimize(CareByNewtonKleinman(next.A, next.G, p.Q, p.R, S0).S(0, 0));
}
BENCHMARK(BM_CareWarmNewton)->Unit(benchmark::kMicrosecond);

void BM_CareEigenvectors(benchmark::State& state) {
  Parts p;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CareByEigenvectors(p.m.A, p.m.G, p.Q, p.R)->S(0, 0));
  }
}
BENCHMARK(BM_CareEigenvectors)->Unit(benchmark::kMicrosecond);

// One warm fixed-point Riccati solve: chord steps in the previous closed loop's modes.
void BM_CareChord(benchmark::State& state) {
  Parts p;
  const Eigen::MatrixXd S0 = CareBySchur(p.m.A, p.m.G, p.Q, p.R).S;
  const Eigen::MatrixXd N = p.m.G * p.R.inverse() * p.m.G.transpose();
  const ModalDecomposition modes = Diagonalize(p.m.A - N * S0);
  const LinearHalfCar next = BuildLinearHalfCar(p.d.vehicle, {1.4951, -0.0911}, {1.4962, -0.0874});
  CareOptions options;
  options.compute_closed_loop_poles = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CareByChord(next.A, next.G, p.Q, p.R, S0, modes, options)->S(0, 0));
  }
}
BENCHMARK(BM_CareChord)->Unit(benchmark::kMicrosecond);

void BM_DiagonalizeClosedLoop(benchmark::State& state) {
  Parts p;
  const PreviewLqrGains g = DesignPreviewLqr(p.m, p.d.vehicle, p.d.control, p.d.road.speed);
  for (auto _ : state) benchmark::DoNotOptimize(Diagonalize(g.Ac).lambda[0]);
}
BENCHMARK(BM_DiagonalizeClosedLoop)->Unit(benchmark::kMicrosecond);

void BM_ModalLyap(benchmark::State& state) {
  Parts p;
  const PreviewLqrGains g = DesignPreviewLqr(p.m, p.d.vehicle, p.d.control, p.d.road.speed);
  const ModalDecomposition modes = Diagonalize(g.Ac);
  for (auto _ : state) benchmark::DoNotOptimize(ModalLyap(modes, p.Q)(0, 0));
}
BENCHMARK(BM_ModalLyap)->Unit(benchmark::kMicrosecond);

// Modal decomposition and interval coefficients of one closed loop (once per iteration).
void BM_SpectralBuild(benchmark::State& state) {
  Parts p;
  const PreviewLqrGains g = DesignPreviewLqr(p.m, p.d.vehicle, p.d.control, p.d.road.speed);
  const std::vector<RoadStepHit> hits = HalfCarRoadHits(p.m, g);
  for (auto _ : state) {
    SpectralStepResponse r(PreviewClosedLoop{g.Ac, g.N, g.S}, hits);
    benchmark::DoNotOptimize(r.eigenvalues()[0]);
  }
}
BENCHMARK(BM_SpectralBuild)->Unit(benchmark::kMicrosecond);

void BM_SpectralResponse(benchmark::State& state) {
  Parts p;
  const PreviewLqrGains g = DesignPreviewLqr(p.m, p.d.vehicle, p.d.control, p.d.road.speed);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ComputeHalfCarResponse(p.d.vehicle, p.m, g, p.d.control, p.d.road).heave_acceleration);
  }
}
BENCHMARK(BM_SpectralResponse)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace halfcar

BENCHMARK_MAIN();
