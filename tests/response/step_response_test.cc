#include "response/step_response.h"

#include <random>

#include <gtest/gtest.h>

#include "control/preview_lqr.h"
#include "response/half_car_response.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

using cd = std::complex<double>;

TEST(ExpDividedDifference, MatchesClosedFormAndItsConfluentLimit) {
  const double tau = 0.7;
  const cd a(-3.0, 5.0), b(-0.5, -2.0);
  const cd closed = (std::exp(a * tau) - std::exp(b * tau)) / (a - b);
  EXPECT_LT(std::abs(internal::ExpDividedDifference(a, b, tau) - closed), 1e-15);
  EXPECT_LT(std::abs(internal::ExpDividedDifference(b, a, tau) - closed), 1e-15);
  // a = b: tau e^{a tau}; and a - b = 1e-13 must not lose digits.
  EXPECT_LT(std::abs(internal::ExpDividedDifference(a, a, tau) - tau * std::exp(a * tau)), 1e-15);
  EXPECT_LT(std::abs(internal::ExpDividedDifference(a, a + cd(1e-13, 0), tau) -
                     tau * std::exp(a * tau)), 1e-14);
  // Very fast decay: no overflow, tends to 0 like 1/|a|.
  EXPECT_TRUE(std::isfinite(std::abs(internal::ExpDividedDifference(cd(-1e4, 0), cd(-2e4, 0), 50))));
  // Phi1 near zero for purely imaginary and mixed arguments.
  const cd y(1e-9, -3e-9);
  EXPECT_LT(std::abs(internal::Phi1(y) - (1.0 + y / 2.0)), 1e-17);
}

struct HalfCarCase {
  PreviewClosedLoop loop;
  std::vector<RoadStepHit> hits;
  Eigen::MatrixXd Ox, Or;
};

HalfCarCase HalfCarSetup(double speed, double preview, double control_weight, bool wheelbase) {
  Design d = testing::SeedDesign();
  d.road.speed = speed;
  d.control.preview_distance = preview;
  d.control.wheelbase_preview = wheelbase;
  d.control.front.control_force = d.control.rear.control_force = control_weight;
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, speed);
  HalfCarCase s;
  s.loop = {g.Ac, g.N, g.S};
  s.hits = HalfCarRoadHits(m, g);
  HalfCarOutputMatrices(d.vehicle, g, s.Ox, s.Or);
  return s;
}

double MaxRelativeDiagonalError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) {
  double worst = 0;
  for (Eigen::Index i = 0; i < ref.rows(); ++i) {
    worst = std::max(worst, std::abs(a(i, i) - ref(i, i)) / ref(i, i));
  }
  return worst;
}

TEST(StepResponseGramian, SpectralAgreesWithVanLoanWhereThatIsWellConditioned) {
  // Moderate control weight and short preview: |lambda|max * T2 is small enough for the
  // anti-stable composite propagation.
  for (bool wheelbase : {true, false}) {
    const HalfCarCase s = HalfCarSetup(25.0, 0.5, 1e-6, wheelbase);
    const Eigen::MatrixXd spectral = SpectralStepResponseGramian(s.loop, s.hits, s.Ox, s.Or);
    const Eigen::MatrixXd vanloan = VanLoanStepResponseGramian(s.loop, s.hits, s.Ox, s.Or);
    EXPECT_LT(MaxRelativeDiagonalError(spectral, vanloan), 1e-9) << "wheelbase " << wheelbase;
    // Off-diagonal (e.g. E[v z] used by the linearization) too, relative to the diagonal.
    const Eigen::VectorXd d = vanloan.diagonal().cwiseSqrt();
    const Eigen::MatrixXd norm = d * d.transpose();
    EXPECT_LT((spectral - vanloan).cwiseQuotient(norm).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(StepResponseGramian, SpectralAgreesWithFrequencyDomainInTheCheapControlTrap) {
  // The paper's vehicle at V = 5 m/s with P_d = 10 m and rho = 0.5e-8: e^{|lambda|max T2}
  // overflows the forward propagation; the spectral form must stay exact.
  const HalfCarCase s = HalfCarSetup(5.0, 10.0, 0.5e-8, true);
  const Eigen::MatrixXd spectral = SpectralStepResponseGramian(s.loop, s.hits, s.Ox, s.Or);
  const Eigen::MatrixXd freq = FrequencyDomainStepResponseGramian(s.loop, s.hits, s.Ox, s.Or, 2e4);
  ASSERT_TRUE(spectral.allFinite());
  for (Eigen::Index i = 0; i < spectral.rows(); ++i) EXPECT_GT(spectral(i, i), 0.0);
  // Tolerance: the frequency route truncates at 2e4 rad/s (tail of jumping outputs
  // approximated to O(1/(dT W^2))).
  EXPECT_LT(MaxRelativeDiagonalError(spectral, freq), 1e-7);
  // Van Loan loses everything here (documented trap): its answer is far off or not finite.
  const Eigen::MatrixXd vanloan = VanLoanStepResponseGramian(s.loop, s.hits, s.Ox, s.Or);
  EXPECT_TRUE(!vanloan.allFinite() || MaxRelativeDiagonalError(vanloan, freq) > 1e-3);
}

TEST(StepResponseGramian, SpectralAgreesWithFrequencyDomainForSeedDesign) {
  const HalfCarCase s = HalfCarSetup(20.0, 2.0, 0.5e-8, true);
  const Eigen::MatrixXd spectral = SpectralStepResponseGramian(s.loop, s.hits, s.Ox, s.Or);
  const Eigen::MatrixXd freq = FrequencyDomainStepResponseGramian(s.loop, s.hits, s.Ox, s.Or, 2e4);
  EXPECT_LT(MaxRelativeDiagonalError(spectral, freq), 1e-7);
}

TEST(StepResponseGramian, PassiveLyapunovTailIsTheWholeAnswerWithoutPreview) {
  // Passive, both hits at t = 0 (rear delay zero): the Gramian is lyap(A, d d').
  Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.5, -0.1}, {1.5, -0.1});
  PreviewClosedLoop loop{m.A, Eigen::MatrixXd::Zero(10, 10), Eigen::MatrixXd::Zero(10, 10)};
  std::vector<RoadStepHit> hits = {{0.0, m.D.col(0), false}, {0.0, m.D.col(1), false}};
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(10, 10);
  const Eigen::MatrixXd gram = SpectralStepResponseGramian(loop, hits, I, 0 * I);
  const Eigen::MatrixXd ref = VanLoanStepResponseGramian(loop, hits, I, 0 * I);
  EXPECT_LT((gram - ref).norm(), 1e-10 * ref.norm());
}

}  // namespace
}  // namespace halfcar
