#include "numerics/anderson.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "support/heap_leftovers.h"

namespace halfcar {
namespace {

// A non-normal contraction of R^4 (spectral radius 0.9) and its offset: x = M x + b.
struct LinearMap {
  Eigen::Matrix4d M;
  Eigen::Vector4d b;
  Eigen::Vector4d FixedPoint() const {
    return (Eigen::Matrix4d::Identity() - M).partialPivLu().solve(b);
  }
  Eigen::VectorXd Residual(const Eigen::VectorXd& x) const { return M * x + b - x; }
};

LinearMap MakeLinearMap() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix4d R, P;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) R(i, j) = u(rng);
  }
  P = Eigen::Matrix4d::Identity() + 0.3 * R;
  const Eigen::Vector4d d(0.9, -0.6, 0.4, 0.2);
  LinearMap map;
  map.M = P * d.asDiagonal() * P.inverse();
  map.b = Eigen::Vector4d(1.0, -2.0, 0.5, 3.0);
  return map;
}

// Error after `steps` calls of Next from x0 = 0.
double ErrorAfter(AndersonMixer& mixer, const LinearMap& map, int steps) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  for (int k = 0; k < steps; ++k) x = mixer.Next(x, map.Residual(x));
  return (x - map.FixedPoint()).norm() / map.FixedPoint().norm();
}

// With the whole history, Anderson on a linear map is GMRES in disguise: after n differences
// the least-squares residual vanishes, so the (n+1)-th step lands on the fixed point.
TEST(AndersonMixer, SolvesALinearContractionInDimensionPlusOneSteps) {
  const LinearMap map = MakeLinearMap();
  for (double mixing : {1.0, 0.5}) {  // the averaged iterate is exact whatever the mixing
    AndersonMixer mixer(4, mixing);
    EXPECT_LT(ErrorAfter(mixer, map, 5), 1e-10) << "mixing " << mixing;
  }
  AndersonMixer deep(8, 1.0);  // depth beyond the dimension changes nothing
  EXPECT_LT(ErrorAfter(deep, map, 5), 1e-10);
  // Plain iteration contracts by about 0.9 per step: far off after 5, ~220 steps for 1e-10.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  for (int k = 0; k < 5; ++k) x = x + map.Residual(x);
  EXPECT_GT((x - map.FixedPoint()).norm() / map.FixedPoint().norm(), 1e-2);
}

// One difference spans one direction of R^4: five steps cannot solve the linear map.
TEST(AndersonMixer, ShallowHistoryIsSlowerThanFullOnTheLinearMap) {
  const LinearMap map = MakeLinearMap();
  AndersonMixer shallow(1, 1.0);
  EXPECT_GT(ErrorAfter(shallow, map, 5), 1e-8);
}

TEST(AndersonMixer, FirstStepIsRelaxedPlainIteration) {
  const Eigen::Vector3d x(1.0, 2.0, -3.0), f(0.5, -1.0, 4.0);
  for (double mixing : {1.0, 0.3}) {
    AndersonMixer mixer(3, mixing);
    const Eigen::VectorXd next = mixer.Next(x, f);
    EXPECT_EQ(next, Eigen::VectorXd(x + mixing * f)) << "mixing " << mixing;
  }
}

// After Reset the mixer behaves exactly like a fresh one: the next step is x + beta f, and
// the steps after it use only differences gathered since.
TEST(AndersonMixer, ResetForgetsTheHistory) {
  const LinearMap map = MakeLinearMap();
  const double mixing = 0.7;
  AndersonMixer used(3, mixing), fresh(3, mixing);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  for (int k = 0; k < 3; ++k) x = used.Next(x, map.Residual(x));
  used.Reset();
  const Eigen::VectorXd y0 = Eigen::Vector4d(0.3, -0.2, 0.1, 0.9);
  const Eigen::VectorXd after_reset = used.Next(y0, map.Residual(y0));
  EXPECT_EQ(after_reset, Eigen::VectorXd(y0 + mixing * map.Residual(y0)));
  EXPECT_EQ(fresh.Next(y0, map.Residual(y0)), after_reset);
  Eigen::VectorXd y = after_reset;
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd a = used.Next(y, map.Residual(y));
    const Eigen::VectorXd b = fresh.Next(y, map.Residual(y));
    EXPECT_EQ(a, b) << "step " << k;
    y = a;
  }
}

// Depth m keeps the last m differences: a mixer that has seen a long run proposes what a
// fresh one proposes after seeing only the last m + 1 iterates.
TEST(AndersonMixer, DepthBoundsTheHistoryWindow) {
  const LinearMap map = MakeLinearMap();
  const int depth = 2;
  AndersonMixer mixer(depth, 1.0);
  std::vector<Eigen::VectorXd> iterates;
  Eigen::VectorXd x = Eigen::Vector4d(5.0, 5.0, -5.0, 1.0);
  Eigen::VectorXd proposal;
  for (int k = 0; k < 6; ++k) {
    iterates.push_back(x);
    proposal = mixer.Next(x, map.Residual(x));
    // Not the proposal itself: keep feeding points that are not Anderson's own, so that the
    // window test does not rely on the iteration converging.
    x = 0.5 * (proposal + x);
  }
  AndersonMixer window(depth, 1.0);
  Eigen::VectorXd windowed;
  for (size_t k = iterates.size() - depth - 1; k < iterates.size(); ++k) {
    windowed = window.Next(iterates[k], map.Residual(iterates[k]));
  }
  EXPECT_EQ(windowed, proposal);
}

// Depth 1, no relaxation, on a scalar f(x) = g(x) - x:
//   x+ = x + f - (dx + df) f / df = x - f dx / df,
// the secant method's step through the last two iterates.
TEST(AndersonMixer, DepthOneIsTheSecantMethodOnAScalarProblem) {
  auto f = [](double x) { return std::cos(x) - x; };
  AndersonMixer mixer(1, 1.0);
  double x_prev = 0.0;
  double x = mixer.Next(Eigen::VectorXd::Constant(1, x_prev), Eigen::VectorXd::Constant(1, f(x_prev)))[0];
  EXPECT_EQ(x, x_prev + f(x_prev));
  for (int k = 0; k < 5; ++k) {
    const double secant = x - f(x) * (x - x_prev) / (f(x) - f(x_prev));
    const double next =
        mixer.Next(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, f(x)))[0];
    EXPECT_NEAR(next, secant, 1e-14 * std::abs(secant)) << "step " << k;
    x_prev = x;
    x = next;
  }
  // The secant method's superlinear order: 6 steps reach the Dottie number cos(x) = x
  // (scipy.optimize.brentq's root, tests/reference/reference_values.py).
  EXPECT_NEAR(x, 0.7390851332151607, 1e-12);
}

// A repeated point gives a zero difference: the least squares must drop it, not divide by it.
TEST(AndersonMixer, RepeatedPointFallsBackToThePlainStep) {
  const Eigen::Vector2d x(1.0, -1.0), f(0.25, 0.5);
  AndersonMixer mixer(2, 0.5);
  mixer.Next(x, f);
  const Eigen::VectorXd next = mixer.Next(x, f);
  ASSERT_TRUE(next.allFinite());
  EXPECT_EQ(next, Eigen::VectorXd(x + 0.5 * f));
}

// Two residual differences equal to 1e-13 of their size: rank 2 at round-off, rank 1 at the
// mixer's threshold 1e-12. The step is the least-squares one on the retained direction
// (against the truncated SVD's), and the same bits whatever the heap held: the threshold
// must be in force when the decomposition is computed, or the solve uses a part of it that
// was never computed. (With the threshold set afterwards, the comparison with the SVD
// failed.)
TEST(AndersonMixer, NearlyCollinearHistoryIsTruncatedTheSameWhateverTheHeapHeld) {
  const Eigen::Vector3d v(1.0, 2.0, -0.5), w(2.0, -1.0, 0.0);  // w orthogonal to v
  const Eigen::Vector3d x0(0.1, 0.2, 0.3), f0(1.0, 1.0, 1.0);
  const Eigen::Vector3d x1 = x0 + Eigen::Vector3d(0.01, 0.0, 0.02), f1 = f0 + v;
  const Eigen::Vector3d x2 = x1 + Eigen::Vector3d(0.0, 0.03, -0.01),
                        f2 = f1 + 1.5 * v + 1e-13 * w;
  auto last_step = [&](double heap_value) {
    AndersonMixer mixer(2, 1.0);
    mixer.Next(x0, f0);
    mixer.Next(x1, f1);
    testing::LeaveHeapHolding(heap_value);  // the sizes the mixer allocates
    return Eigen::VectorXd(mixer.Next(x2, f2));
  };
  const Eigen::VectorXd clean = last_step(0.0);
  const Eigen::VectorXd dirty = last_step(std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(dirty.allFinite());
  EXPECT_EQ(dirty, clean);
  Eigen::Matrix<double, 3, 2> DX, DF;
  DX << x1 - x0, x2 - x1;
  DF << f1 - f0, f2 - f1;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(DF, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-12);
  ASSERT_EQ(svd.rank(), 1);
  const Eigen::VectorXd gamma = svd.solve(Eigen::VectorXd(f2));
  const Eigen::VectorXd expected = x2 + f2 - (DX + DF) * gamma;
  EXPECT_LT((clean - expected).norm(), 1e-10 * expected.norm());
}

}  // namespace
}  // namespace halfcar
