// Time integration: steady-state harmonic response against the linear frequency response,
// clipped actuator passivity, time-step convergence.
#include "simulation/half_car_simulation.h"

#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "simulation/monte_carlo.h"
#include "solver/statistical_linearization.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

using cd = std::complex<double>;

// With alpha = 1 the Bouc–Wen variable does not act on the mechanics, so the nonlinear model
// is the linear closed loop; a harmonic road must give the steady state
//   x = (i w I - Ac)^-1 (D w' - N r) e^{i w t} with r from the preview response.
TEST(HalfCarSimulation, HarmonicSteadyStateMatchesTheFrequencyResponse) {
  const Design design = testing::SeedDesign(2.0, 1.0);
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  const NonlinearHalfCar model(design.vehicle);
  const PreviewFeedforward ff(lin.gains, model.road_matrix());
  const double delay = design.vehicle.wheelbase() / design.road.speed;
  const double dt = 1e-3;
  const int steps = 12000;
  for (double w : {2 * M_PI * 1.2, 60.0, 300.0}) {
    const cd rear(std::polar(1.0, -w * delay));
    const Eigen::Vector2cd g = ff.Control(0, w) + rear * ff.Control(1, w);
    RealizationInputs in;
    in.time_step = dt;
    in.samples.resize(2 * steps + 1, input::kCount);
    for (int j = 0; j <= 2 * steps; ++j) {
      const cd e = std::polar(1.0, w * j * 0.5 * dt);
      in.samples(j, input::kFrontRoadVelocity) = e.real();
      in.samples(j, input::kRearRoadVelocity) = (rear * e).real();
      in.samples(j, input::kFrontFeedforward) = (g(0) * e).real();
      in.samples(j, input::kRearFeedforward) = (g(1) * e).real();
    }
    TimeHistory h;
    SimulateRealization(model, lin.gains.feedback, in, {steps, 0, Actuator::kActive}, &h);
    const Eigen::VectorXcd r = ff.PreviewSignal(0, w) + rear * ff.PreviewSignal(1, w);
    const Eigen::VectorXcd forcing = lin.model.D.col(0).cast<cd>() +
                                     rear * lin.model.D.col(1).cast<cd>() -
                                     lin.gains.N.cast<cd>() * r;
    const Eigen::MatrixXcd shifted =
        cd(0, w) * Eigen::MatrixXcd::Identity(10, 10) - lin.gains.Ac.cast<cd>();
    const Eigen::VectorXcd x = shifted.partialPivLu().solve(forcing);
    Eigen::MatrixXd Ox, Or;
    HalfCarOutputMatrices(design.vehicle, lin.gains, Ox, Or);
    const Eigen::VectorXcd o = Ox.cast<cd>() * x + Or.cast<cd>() * r;
    // Last second (after 11 s the start-up transient has decayed below 1e-8).
    for (int c : {output::kFrontTyreDeflection, output::kRearStroke, output::kFrontControlForce,
                  output::kRearStrokeVelocity, output::kHeaveAcceleration}) {
      double err = 0;
      for (int n = steps - 1000; n <= steps; ++n) {
        err = std::max(err, std::abs(h.outputs(n, c) - (o(c) * std::polar(1.0, w * n * dt)).real()));
      }
      // RK4 phase error ~ (w dt)^4 / 120 of the amplitude, plus 1e-7 for the transient.
      const double tol = (std::pow(w * dt, 4) / 120 + 1e-7) * std::abs(o(c)) * 5;
      EXPECT_LT(err, tol) << "w " << w << " output " << c << " amplitude " << std::abs(o(c));
    }
  }
}

TEST(HalfCarSimulation, ClippedSemiActiveNeverInjectsEnergy) {
  const Design design = testing::SeedDesign(2.0);
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions opt;
  opt.duration = 10;
  opt.transient = 1;
  opt.actuator = Actuator::kSemiActiveClipped;
  FirstRealization first;
  RunRealization(design, lin, opt, 0, &first);
  const Eigen::MatrixXd& o = first.history.outputs;
  const Eigen::MatrixXd& demanded = first.history.demanded_force;
  int clipped = 0, passed = 0;
  for (Eigen::Index n = 0; n < o.rows(); ++n) {
    const double pf = o(n, output::kFrontControlForce) * o(n, output::kFrontStrokeVelocity);
    const double pr = o(n, output::kRearControlForce) * o(n, output::kRearStrokeVelocity);
    ASSERT_LE(pf, 0.0) << n;
    ASSERT_LE(pr, 0.0) << n;
    for (int a = 0; a < 2; ++a) {
      const double applied = o(n, output::kFrontControlForce + a);
      if (applied == 0.0) {
        ++clipped;
      } else {
        EXPECT_EQ(applied, demanded(n, a));
        ++passed;
      }
    }
  }
  // The active design asks for power often: the clipping is exercised both ways.
  EXPECT_GT(clipped, o.rows() / 5);
  EXPECT_GT(passed, o.rows() / 5);
}

// Halving the step changes each realization's rms by far less than the sampling error of a
// Monte Carlo estimate over these realizations.
TEST(HalfCarSimulation, HalvingTheTimeStepChangesLessThanTheSamplingError) {
  const Design design = testing::SeedDesign(2.0);
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  MonteCarloOptions coarse;
  coarse.duration = 20;
  coarse.transient = 4;
  coarse.time_step = 1e-3;  // the default
  MonteCarloOptions fine = coarse;
  fine.time_step = 5e-4;
  const int R = 6;
  Eigen::MatrixXd ms_coarse(R, output::kCount), ms_fine(R, output::kCount);
  for (int i = 0; i < R; ++i) {
    ms_coarse.row(i) = RunRealization(design, lin, coarse, i).mean_square.transpose();
    ms_fine.row(i) = RunRealization(design, lin, fine, i).mean_square.transpose();
  }
  const RmsStatistics s = PoolRms(ms_coarse);
  for (int c = 0; c < output::kCount; ++c) {
    double worst = 0;
    for (int i = 0; i < R; ++i) {
      worst = std::max(worst, std::abs(std::sqrt(ms_coarse(i, c)) - std::sqrt(ms_fine(i, c))));
    }
    EXPECT_LT(worst, 0.02 * s.standard_error(c)) << c;
  }
}


// Inputs of realizations 0..3 of `design` as a Monte Carlo samples them.
std::vector<RealizationInputs> FourRealizations(const Design& design,
                                                const EquivalentLinearSolution& lin,
                                                const MonteCarloOptions& opt) {
  const NonlinearHalfCar model(design.vehicle);
  const PreviewFeedforward ff(lin.gains, model.road_matrix());
  std::vector<RealizationInputs> in;
  for (int i = 0; i < kLanes; ++i) {
    std::mt19937_64 rng = RealizationGenerator(opt.seed, static_cast<std::uint64_t>(i));
    const RoadProfile road(design.road, opt.road, rng);
    in.push_back(BuildRealizationInputs(road, ff, design.vehicle.wheelbase() / design.road.speed,
                                        opt.time_step, opt.steps()));
  }
  return in;
}

void ExpectSameBits(const RealizationResult& a, const RealizationResult& b, const char* what) {
  EXPECT_EQ(a.samples, b.samples) << what;
  EXPECT_TRUE(a.mean_square == b.mean_square) << what;
  EXPECT_TRUE(a.ride == b.ride) << what;
}

// Realizations side by side in SIMD lanes: each lane's result is, bit for bit, the realization
// integrated alone, in any lane position, beside any others, with either actuator law and on
// either instruction set; the histories of the first are those of it alone.
TEST(SimulateRealizations, EachLaneGivesTheBitsOfItsRealizationAlone) {
  Design design = testing::SeedDesign(2.0);
  design.vehicle.points = {{"driver", 0.3}, {"rear_passenger", -0.8}};
  design.vehicle.front.rattle_space = 0.003;  // small, so that the bump-stop counts run
  design.vehicle.rear.rattle_space = 0.003;
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  const NonlinearHalfCar model(design.vehicle);
  MonteCarloOptions opt;
  opt.duration = 3;
  opt.transient = 0.5;
  const std::vector<RealizationInputs> in = FourRealizations(design, lin, opt);
  for (Actuator actuator : {Actuator::kActive, Actuator::kSemiActiveClipped}) {
    SimulationSettings settings{opt.steps(), opt.transient_steps(), actuator, design.road.speed};
    std::vector<RealizationResult> alone;
    std::vector<TimeHistory> histories(kLanes);
    for (int i = 0; i < kLanes; ++i) {
      alone.push_back(SimulateRealization(model, lin.gains.feedback, in[i], settings, &histories[i]));
    }
    const RideColumns c{static_cast<int>(design.vehicle.points.size())};
    EXPECT_GT(alone[0].ride(c.BumpStopHitsPerKm(0)) + alone[1].ride(c.BumpStopHitsPerKm(0)), 0.0);
    // Different roads give different numbers: lanes do not merely repeat one another.
    EXPECT_NE(alone[0].mean_square(0), alone[1].mean_square(0));

    TimeHistory history;
    const std::vector<RealizationResult> all =
        SimulateRealizations(model, lin.gains.feedback, {&in[0], &in[1], &in[2], &in[3]}, settings,
                             &history);
    const std::vector<RealizationResult> reversed =
        SimulateRealizations(model, lin.gains.feedback, {&in[3], &in[2], &in[1], &in[0]}, settings);
    const std::vector<RealizationResult> two =
        SimulateRealizations(model, lin.gains.feedback, {&in[2], &in[1]}, settings);
    for (int i = 0; i < kLanes; ++i) {
      ExpectSameBits(all[i], alone[i], "in order");
      ExpectSameBits(reversed[kLanes - 1 - i], alone[i], "reversed");
    }
    ExpectSameBits(two[0], alone[2], "first of two");
    ExpectSameBits(two[1], alone[1], "second of two");
    EXPECT_TRUE(history.outputs == histories[0].outputs);
    EXPECT_TRUE(history.demanded_force == histories[0].demanded_force);
    EXPECT_TRUE(history.time == histories[0].time);

    if (UseAvx2Variants()) {
      ScopedBaselineVariants baseline_only;
      const std::vector<RealizationResult> baseline =
          SimulateRealizations(model, lin.gains.feedback, {&in[0], &in[1], &in[2], &in[3]}, settings);
      for (int i = 0; i < kLanes; ++i) ExpectSameBits(baseline[i], alone[i], "baseline");
    }
  }
  // Without AVX2 only the baseline variant exists, and the comparison above is skipped.
  std::cout << "SimulateRealizations ran on " << ActiveVariants() << "\n";
}

TEST(SimulateRealizations, ADivergingRealizationIsReportedWithItsTime) {
  const Design design = testing::SeedDesign(2.0);
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  const NonlinearHalfCar model(design.vehicle);
  MonteCarloOptions opt;
  opt.duration = 2;
  opt.transient = 0.5;
  std::vector<RealizationInputs> in = FourRealizations(design, lin, opt);
  in[2].samples(1000, input::kFrontRoadVelocity) = std::numeric_limits<double>::quiet_NaN();
  const SimulationSettings settings{opt.steps(), opt.transient_steps(), Actuator::kActive,
                                    design.road.speed};
  for (bool baseline : {false, true}) {
    std::optional<ScopedBaselineVariants> baseline_only;
    if (baseline) baseline_only.emplace();
    const SimulationSettings& s = settings;
    try {
      SimulateRealizations(model, lin.gains.feedback, {&in[0], &in[1], &in[2], &in[3]}, s);
      ADD_FAILURE() << "no error";
    } catch (const SolverError& e) {
      // Half step 1000 is the first stage of step 500, t = 0.5 s.
      EXPECT_NE(std::string(e.what()).find("diverged at t = 0.5 s"), std::string::npos) << e.what();
    }
    // The others alone, and beside each other, are unaffected.
    EXPECT_NO_THROW(SimulateRealizations(model, lin.gains.feedback, {&in[0], &in[3]}, s));
  }
  EXPECT_THROW(SimulateRealization(model, lin.gains.feedback, in[2], settings), SolverError);
  EXPECT_THROW(SimulateRealizations(model, lin.gains.feedback, {}, settings), std::invalid_argument);
  EXPECT_THROW(SimulateRealizations(model, lin.gains.feedback,
                                    {&in[0], &in[1], &in[2], &in[3], &in[0]}, settings),
               std::invalid_argument);
}

}  // namespace
}  // namespace halfcar
