#include "solver/statistical_linearization.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "control/riccati.h"
#include "linearization/gaussian_bouc_wen.h"
#include "numerics/modal_decomposition.h"
#include "support/design_campaign.h"
#include "support/heap_leftovers.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

TEST(StatisticalLinearization, SeedVehicleWholeChainMatchesReferenceFigures) {
  // docs/method.md §6: n = 1, V = 20, P_d = 2, wheelbase preview. The figures are those
  // tests/reference/reference_values.py prints from bench/reference/scipy_evaluate.py (the
  // method in plain SciPy), to 5 digits.
  const EquivalentLinearSolution s = SolveEquivalentLinearization(testing::SeedDesign());
  const HalfCarResponse& r = s.response;
  auto near5 = [](double value, double ref) { EXPECT_NEAR(value, ref, 0.6e-4 * std::abs(ref)); };
  near5(r.front.tyre_deflection * 1e3, 4.2210);
  near5(r.rear.tyre_deflection * 1e3, 3.9314);
  near5(r.front.suspension_stroke * 1e3, 7.9984);
  near5(r.rear.suspension_stroke * 1e3, 5.9854);
  near5(r.front.control_force, 251.32);
  near5(r.rear.control_force, 175.54);
  near5(r.heave_acceleration, 0.93152);
  near5(s.front.C, 1.49522);
  near5(s.front.K, -0.091048);
}

TEST(StatisticalLinearization, SolutionIsAFixedPointOfTheLinearizationMap) {
  const Design d = testing::SeedDesign();
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, s.response.front_stroke);
  const LinearizedHysteresis r = LinearizeBoucWen(d.vehicle.rear.bouc_wen, s.response.rear_stroke);
  EXPECT_NEAR(f.C, s.front.C, 1e-10 * std::abs(s.front.C));
  EXPECT_NEAR(f.K, s.front.K, 1e-10 * std::abs(s.front.K));
  EXPECT_NEAR(r.C, s.rear.C, 1e-10 * std::abs(s.rear.C));
  EXPECT_NEAR(r.K, s.rear.K, 1e-10 * std::abs(s.rear.K));
}

// The closed-loop modes come from the previous iterate's (or the Riccati route's) basis by
// RefineDiagonalization: they must decompose the final closed loop as well as a fresh
// decomposition does, for the seed and for a slow, strongly nonlinear hysteretic mode.
TEST(StatisticalLinearization, ClosedLoopModesAreAsAccurateAsAFreshDecomposition) {
  Design slow = testing::SeedDesign();
  slow.vehicle.front.bouc_wen.n = slow.vehicle.rear.bouc_wen.n = 3;
  for (const Design& d : {testing::SeedDesign(), slow}) {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
    const Eigen::MatrixXd& Ac = s.gains.Ac;
    auto residual = [&](const ModalDecomposition& m) {
      return (Ac.cast<std::complex<double>>() * m.V - m.V * m.lambda.asDiagonal()).norm() /
             (Ac.norm() * m.V.norm());
    };
    const ModalDecomposition fresh = Diagonalize(Ac);
    EXPECT_LT(residual(s.closed_loop), std::max(10 * residual(fresh), 1e-15));
    EXPECT_LT((s.closed_loop.T_inv * Ac * s.closed_loop.T - s.closed_loop.D).norm(),
              1e-12 * Ac.norm());
  }
}

// Same design, same bits, whatever ran before in the process: every design of a campaign
// slice solved twice, the second time after other blocks were allocated, filled with NaN
// and freed, so that the heap holds other leftovers and the solve's matrices sit at other
// addresses (the allocator keeps its own words in the first 16 bytes of a freed block: those
// hold pointers, not NaN). Two defects made this test fail:
// - Anderson's least squares once read a part of its decomposition that was never computed:
//   6 of these designs then took 12, 13 or 14 iterations to slightly different solutions;
// - SLICOT's rounding depended on where its arrays sat: design 231, whose Riccati solve then
//   fell back to Newton–Kleinman, differed by about 2e-13 relative, by where the heap had
//   put its matrices, until every array went to SLICOT through aligned staging. Its solve no
//   longer takes that route (the eigenvector method comes first);
//   PreviewLqr.NewtonKleinmanGivesTheSameBitsWhereverItsDataSit checks the route itself.
// Memcheck.HardDesignsSolvedTwice runs it under valgrind, whose allocator places every block
// elsewhere and which reports any use of unwritten memory in a comparison below.
TEST(StatisticalLinearization, SameDesignGivesTheSameBitsWhateverRanBefore) {
  int compared = 0;
  for (int i = 200; i < 260; ++i) {
    const Design d = testing::CampaignDesign(testing::kCampaignSeed, i);
    EquivalentLinearSolution first;
    try {
      first = SolveEquivalentLinearization(d);
    } catch (const SolverError&) {
      continue;
    }
    testing::LeaveHeapHolding(std::numeric_limits<double>::quiet_NaN());
    const EquivalentLinearSolution again = SolveEquivalentLinearization(d);
    ++compared;
    EXPECT_EQ(again.iterations, first.iterations) << "design " << i;
    EXPECT_EQ(again.front.K, first.front.K) << "design " << i;
    EXPECT_EQ(again.rear.C, first.rear.C) << "design " << i;
    EXPECT_EQ(again.response.covariance, first.response.covariance) << "design " << i;
  }
  EXPECT_GE(compared, 50);
}

TEST(StatisticalLinearization, AndersonBeatsDampedIterationToTheSameFixedPoint) {
  Design d = testing::SeedDesign();
  const EquivalentLinearSolution anderson = SolveEquivalentLinearization(d);
  LinearizationOptions damped_options;
  damped_options.method = LinearizationOptions::Method::kDamped;
  const EquivalentLinearSolution damped = SolveEquivalentLinearization(d, damped_options);
  EXPECT_LE(2 * anderson.iterations, damped.iterations)
      << anderson.iterations << " vs " << damped.iterations;
  // Convergence is tested on the rate scale |C| sigma_v + |K| sigma_z (docs/method.md §5), so
  // K is known to that scale over sigma_z: here about 200 |K|.
  const GaussianStrokeStatistics& st = damped.response.front_stroke;
  const double k_scale = std::abs(damped.front.K) +
                         std::abs(damped.front.C) * st.velocity_std / st.z_std;
  EXPECT_NEAR(anderson.front.K, damped.front.K, 1e-9 * k_scale);
  EXPECT_NEAR(anderson.rear.C, damped.rear.C, 1e-9);
  // One cold Riccati solve, every later one warm from the previous iterate, and the cheap
  // routes (eigenvectors cold, chord warm) suffice on this well-conditioned design.
  EXPECT_EQ(anderson.riccati_eigenvector_solves, 1);
  EXPECT_EQ(anderson.riccati_schur_solves, 0);
  EXPECT_EQ(anderson.riccati_chord_solves, anderson.iterations - 1);
}

TEST(StatisticalLinearization, FastRiccatiRoutesAgreeWithSchurAtTheFixedPoint) {
  Design d = testing::SeedDesign();
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  // The final controller (chord steps in the loop) against an independent cold Schur solve
  // on the final equivalent model.
  const CareSolution schur =
      CareBySchur(s.model.A, s.model.G, LqrStateWeight(d.control), LqrControlWeight(d.control));
  EXPECT_LT((s.gains.S - schur.S).norm(), 1e-10 * schur.S.norm());
  // Relaxing Anderson's update changes the path, not the fixed point.
  LinearizationOptions relaxed_options;
  relaxed_options.anderson_mixing = 0.5;
  const EquivalentLinearSolution relaxed = SolveEquivalentLinearization(d, relaxed_options);
  EXPECT_NEAR(relaxed.front.K, s.front.K, 1e-9 * std::abs(s.front.K));
  EXPECT_NEAR(relaxed.rear.C, s.rear.C, 1e-9 * std::abs(s.rear.C));
  EXPECT_LT(s.iterations, relaxed.iterations);
}

TEST(StatisticalLinearization, StrongHysteresisAndGeneralExponentsConverge) {
  for (double n : {1.0, 1.5, 2.0, 3.0}) {
    Design d = testing::SeedDesign();
    for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
      a->alpha = 0.05;
      a->bouc_wen = {1.0, 30.0, 60.0, n};  // z saturates near 1 cm for n = 1
    }
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
    EXPECT_LT(s.iterations, 30) << "n " << n;
    EXPECT_LT(s.front.K, 0.0);
  }
}

TEST(StatisticalLinearization, LongPreviewAtLowSpeedStaysAccurate) {
  Design d = testing::SeedDesign();
  d.road.speed = 5.0;
  d.control.preview_distance = 10.0;
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  // Cross-check the converged closed loop with the frequency-domain route.
  const HalfCarResponse freq = ComputeHalfCarResponse(d.vehicle, s.model, s.gains, d.control,
                                                      d.road, GramianMethod::kFrequencyDomain);
  EXPECT_NEAR(s.response.front.tyre_deflection, freq.front.tyre_deflection,
              1e-7 * freq.front.tyre_deflection);
  EXPECT_NEAR(s.response.rear.control_force, freq.rear.control_force,
              1e-7 * freq.rear.control_force);
  EXPECT_NEAR(s.response.heave_acceleration, freq.heave_acceleration,
              1e-7 * freq.heave_acceleration);
}

TEST(StatisticalLinearization, NonConvergenceIsReportedWithIterationAndResidual) {
  Design d = testing::SeedDesign();
  LinearizationOptions options;
  options.max_iterations = 2;
  try {
    SolveEquivalentLinearization(d, options);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not converge: 2 iterations"), std::string::npos) << what;
    EXPECT_NE(what.find("last relative change"), std::string::npos) << what;
  }
}

// The body-acceleration weights (docs/method.md §3): a weight of 1e-12 [s^4/m^2] adds about
// 1e-12 to a cost of order 1 (the seed's tyre and stroke terms), so it moves no output by more
// than about 1e-12 relative; the bound, 1e-9, is the fixed point's own tolerance (1e-10)
// with a margin. A growing heave weight lowers the rms heave acceleration: each weight's
// optimum has the lowest cost among all gains, the heave term weighted more each time.
TEST(StatisticalLinearization, ATinyAccelerationWeightChangesNoOutput) {
  const Design d = testing::SeedDesign();
  Design tiny = d;
  tiny.control.body = {1e-12, 1e-12};
  const EquivalentLinearSolution a = SolveEquivalentLinearization(d);
  const EquivalentLinearSolution b = SolveEquivalentLinearization(tiny);
  const Eigen::MatrixXd& P = a.response.covariance;
  for (int i = 0; i < output::kCount; ++i) {
    EXPECT_NEAR(std::sqrt(b.response.covariance(i, i)), std::sqrt(P(i, i)), 1e-9 * std::sqrt(P(i, i)))
        << "output " << i;
  }
  EXPECT_NEAR(b.response.performance_index, a.response.performance_index,
              1e-9 * a.response.performance_index);
  // Not the same computation: the cross-weighted route ran.
  EXPECT_NE(b.gains.cross_feedback.norm(), 0.0);
}

TEST(StatisticalLinearization, AGrowingHeaveWeightLowersTheHeaveAcceleration) {
  Design d = testing::SeedDesign();
  double previous = SolveEquivalentLinearization(d).response.heave_acceleration;
  const double paper = previous;
  for (double q : {1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 10.0}) {
    d.control.body.heave_acceleration = q;
    const double heave = SolveEquivalentLinearization(d).response.heave_acceleration;
    EXPECT_LT(heave, previous) << "heave weight " << q;
    previous = heave;
  }
  // And by much: the paper's weights leave the comfort to the stroke and tyre terms.
  EXPECT_LT(previous, 0.5 * paper);
}

TEST(StatisticalLinearization, PassiveAndPlainLqrAreSpecialCases) {
  Design d = testing::SeedDesign();
  d.control.law = ControlLaw::kPassive;
  const EquivalentLinearSolution passive = SolveEquivalentLinearization(d);
  EXPECT_EQ(passive.response.front.control_force, 0.0);
  d = testing::SeedDesign();
  d.control.preview_distance = 0;
  d.control.wheelbase_preview = false;
  const EquivalentLinearSolution lqr = SolveEquivalentLinearization(d);
  EXPECT_FALSE(lqr.gains.rear_previewed);
  // Plain LQR is worse than preview LQR in its own index.
  const EquivalentLinearSolution preview = SolveEquivalentLinearization(testing::SeedDesign());
  EXPECT_GT(lqr.response.performance_index, preview.response.performance_index);
}

}  // namespace
}  // namespace halfcar

namespace halfcar {
namespace {

// Campaign designs (tests/support/design_campaign.h) that exercise each stage.
TEST(StatisticalLinearizationStages, StrongHysteresisOnARoughRoadIsReachedByContinuation) {
  // Initial sigma_z 4.3 times the front spring's bound: Anderson and Newton leave C > 0.
  const Design d = testing::CampaignDesign(testing::kCampaignSeed, 7);
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  EXPECT_GT(s.initial_saturation, 4.0);
  EXPECT_EQ(s.stage, FixedPointStage::kContinuation);
  EXPECT_GE(s.continuation_steps, 2);
  EXPECT_LE(s.residual, 1e-10);
  EXPECT_GT(s.front.C, 0.0);
  EXPECT_GT(s.rear.C, 0.0);
  // The closure's ceiling, well inside the true bound.
  EXPECT_LT(s.front_saturation, 0.65);
  EXPECT_LT(s.rear_saturation, 0.65);
  // A fixed point by a second route: the map re-applied at the solution's statistics.
  const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, s.response.front_stroke);
  EXPECT_NEAR(f.C, s.front.C, 1e-8 * std::abs(s.front.C));
}

TEST(StatisticalLinearizationStages, NearlyLinearHysteresisConvergesOnTheRateScale) {
  // n > 1 at low excitation: the closure's K_f is about -3e-9 1/s, where the Riccati split
  // is undecidable; K sits on its floor and the relative test on K would never pass.
  const Design d = testing::CampaignDesign(testing::kCampaignSeed, 142);
  const EquivalentLinearSolution s = SolveEquivalentLinearization(d);
  EXPECT_LE(s.residual, 1e-10);
  const GaussianStrokeStatistics& st = s.response.front_stroke;
  const double rate = std::abs(s.front.C) * st.velocity_std;
  EXPECT_NEAR(s.front.K, -1e-6 * rate / st.z_std, 1e-8 * rate / st.z_std);
  // K z is a millionth of C v: the floor cannot move the responses by more than that.
  EXPECT_LE(std::abs(s.front.K) * st.z_std, 1.01e-6 * rate);
  const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, st);
  EXPECT_GT(f.K, s.front.K);  // the closure's own K is smaller still
}

TEST(StatisticalLinearizationStages, SaturatedHysteresisIsATypedPhysicalFailure) {
  // Initial sigma_z 0.129 m against a 72.2 mm bound: the continuation stalls at 17.8 % of
  // the roughness, well inside the budget (docs/method.md §11).
  const Design d = testing::CampaignDesign(1, 4681);
  try {
    SolveEquivalentLinearization(d);
    FAIL() << "expected a saturation failure";
  } catch (const SolverError& e) {
    EXPECT_EQ(e.reason(), SolverFailure::kSaturated);
    const std::string what = e.what();
    EXPECT_NE(what.find("the hysteretic displacement saturates"), std::string::npos) << what;
    EXPECT_NE(what.find("(A/(beta+gamma))^(1/n) = 0.0722 m"), std::string::npos) << what;
    EXPECT_NE(what.find("use `simulate`"), std::string::npos) << what;
  }
}

TEST(StatisticalLinearizationStages, TheBudgetCoversAllStages) {
  const Design d = testing::CampaignDesign(testing::kCampaignSeed, 7);
  LinearizationOptions o;
  o.max_iterations = 30;  // the continuation needs more
  try {
    const EquivalentLinearSolution s = SolveEquivalentLinearization(d, o);
    FAIL() << "converged in " << s.iterations;
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("in 30 iterations"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace halfcar
