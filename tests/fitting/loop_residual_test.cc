#include "fitting/loop_residual.h"

#include <cmath>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "fitting/synthetic_loops.h"

namespace halfcar {
namespace {

SharedVector Spring(double n, double damping) {
  SharedVector p{};
  p[fit_parameter::kStiffness] = 20000; p[fit_parameter::kAlpha] = 0.4; p[fit_parameter::kDamping] = damping; p[fit_parameter::kA] = 1.2;
  p[fit_parameter::kBeta] = 0.3 * 200 * std::pow(0.006, 1 - n);
  p[fit_parameter::kGamma] = 0.7 * 200 * std::pow(0.006, 1 - n);  // saturation near 6 mm
  p[fit_parameter::kN] = n; p[fit_parameter::kForceOffset] = 12;
  return p;
}

LoopData Loop(const SharedVector& p, int samples = 400) {
  SyntheticLoopSpec spec;
  spec.amplitude = 0.015; spec.frequency = 1.5; spec.cycles = 2; spec.samples = samples;
  return SimulateLoop(p, spec);
}

TEST(LoopResidual, SmoothRateMatchesModelLawAwayFromZero) {
  for (double n : {1.0, 1.5, 2.0, 3.2}) {
    const SharedVector p = Spring(n, 0);
    for (double z : {-0.008, -0.001, 0.0005, 0.004}) {
      for (double v : {-0.2, 0.05, 0.3}) {
        const double expected = BoucWenRate(BoucWenOf(p), z, v);
        const double got = SmoothBoucWenRate(p[fit_parameter::kA], p[fit_parameter::kBeta], p[fit_parameter::kGamma], p[fit_parameter::kN], z, v, 1e-22);
        EXPECT_NEAR(got, expected, 1e-9 * std::abs(expected) + 1e-12) << n << " " << z << " " << v;
      }
    }
  }
}

// |z|^n by multiplication for n = 1..4 against std::pow (a few roundings apart), and exactly
// exp(n ln a) for any other exponent.
TEST(LoopResidual, PowerByMultiplicationAgreesWithPow) {
  for (double a : {1e-9, 3.7e-4, 0.006, 0.5, 1.0, 2.5}) {
    for (double n : {1.0, 2.0, 3.0, 4.0}) {
      EXPECT_NEAR(BoucWenPower(a, n), std::pow(a, n), 1e-15 * std::pow(a, n)) << a << " " << n;
    }
    EXPECT_EQ(BoucWenPower(a, 1.0), a);
    for (double n : {0.5, 1.0000001, 1.37, 2.9999999, 4.5}) {
      EXPECT_EQ(BoucWenPower(a, n), std::exp(n * std::log(a))) << a << " " << n;
    }
  }
}

// The Jet overload (chain rule on scalars): its value bit for bit the double law's (a cost
// and a Jacobian evaluation at one point agree), and to rounding the generic template's in Jet
// arithmetic (which takes |z|^n by exp and log for every n); the same derivatives as Jet
// arithmetic to rounding, and both against central differences in each of the five inputs.
TEST(LoopResidual, JetRateByTheChainRuleMatchesJetArithmetic) {
  using J = ceres::Jet<double, 5>;
  for (double n : {1.0, 1.37, 2.0, 3.0, 3.2, 4.0}) {
    const SharedVector p = Spring(n, 0);
    for (double z : {-0.008, -1e-7, 0.0, 0.0005, 0.004}) {
      for (double v : {-0.2, 0.0, 0.3}) {
        const double in[5] = {p[fit_parameter::kA], p[fit_parameter::kBeta],
                              p[fit_parameter::kGamma], n, z};
        J x[5];
        for (int k = 0; k < 5; ++k) x[k] = J(in[k], k);
        const double eps2 = 1e-18;
        const J fast = SmoothBoucWenRate(x[0], x[1], x[2], x[3], x[4], v, eps2);
        const J generic = SmoothBoucWenRate<J>(x[0], x[1], x[2], x[3], x[4], v, eps2);
        EXPECT_EQ(fast.a, SmoothBoucWenRate(in[0], in[1], in[2], in[3], in[4], v, eps2))
            << n << " " << z << " " << v;
        // On the scale of the law's three terms, which cancel in part.
        const double terms = std::abs(in[0] * v) + (std::abs(in[1]) + std::abs(in[2])) *
                                                       std::pow(std::abs(z), n) * std::abs(v);
        EXPECT_NEAR(fast.a, generic.a, 1e-15 * terms) << n << " " << z << " " << v;
        for (int k = 0; k < 5; ++k) {
          EXPECT_NEAR(fast.v[k], generic.v[k], 1e-13 * (std::abs(generic.v[k]) + 1.0))
              << k << ": " << n << " " << z << " " << v;
          // Near z = 0 the law bends on the scale eps = 1e-9: no difference step resolves it
          // above round-off, and the comparison with Jet arithmetic above covers it.
          if (k == 4 && std::abs(z) < 1e-4) continue;
          double up[5], down[5];
          std::copy(in, in + 5, up);
          std::copy(in, in + 5, down);
          const double h = 1e-6 * std::max(std::abs(in[k]), 1e-6);
          up[k] += h;
          down[k] -= h;
          const double fd = (SmoothBoucWenRate(up[0], up[1], up[2], up[3], up[4], v, eps2) -
                             SmoothBoucWenRate(down[0], down[1], down[2], down[3], down[4], v, eps2)) /
                            (2 * h);
          EXPECT_NEAR(fast.v[k], fd, 1e-5 * (std::abs(fd) + 1.0)) << k << ": " << n << " " << z << " " << v;
        }
      }
    }
  }
}

TEST(LoopResidual, TrajectoryMatchesIndependentSimulator) {
  // The simulator integrates with the exact sinusoidal velocity and 20 steps per sample; the
  // residual with piecewise-linear displacement. Bouc–Wen is rate independent, so both give
  // the same z at the samples up to the missed peaks between samples.
  for (double n : {1.0, 2.0}) {
    const SharedVector p = Spring(n, 500);
    const LoopData loop = Loop(p, 2000);
    LoopResidual residual(loop);
    std::vector<double> r(loop.size());
    const double z0 = 0.0;
    ASSERT_TRUE(residual(p.data(), &z0, r.data()));
    double force_range = 0;
    for (double f : loop.force) force_range = std::max(force_range, std::abs(f));
    for (size_t i = 0; i < loop.size(); ++i) EXPECT_NEAR(r[i], 0.0, 2e-4 * force_range) << i;
  }
}

// Residual Jacobian by autodiff against central differences, at points where z crosses 0
// (each half cycle) and for n < 2 where |z|^n is not smooth.
TEST(LoopResidual, AutodiffJacobianMatchesCentralDifferences) {
  for (double n : {1.0, 1.4, 2.0, 2.7}) {
    SharedVector p = Spring(n, 300);
    const LoopData loop = Loop(p, 300);
    // Evaluate away from the data-generating point so residuals are not zero.
    p[fit_parameter::kStiffness] *= 1.1; p[fit_parameter::kAlpha] *= 0.9; p[fit_parameter::kBeta] *= 1.2; p[fit_parameter::kGamma] *= 0.8; p[fit_parameter::kN] += 0.05;
    double z0 = 0.001;
    auto* functor = new LoopResidual(loop);
    ceres::AutoDiffCostFunction<LoopResidual, ceres::DYNAMIC, fit_parameter::kNumShared, 1> cost(
        functor, functor->num_residuals());
    const int m = static_cast<int>(loop.size());
    std::vector<double> r(m), js(m * fit_parameter::kNumShared), jz(m);
    const double* params[2] = {p.data(), &z0};
    double* jac[2] = {js.data(), jz.data()};
    ASSERT_TRUE(cost.Evaluate(params, r.data(), jac));
    auto residuals = [&](const SharedVector& q, double zq) {
      std::vector<double> out(m);
      const double* pp[2] = {q.data(), &zq};
      EXPECT_TRUE(cost.Evaluate(pp, out.data(), nullptr));
      return out;
    };
    for (int j = 0; j <= fit_parameter::kNumShared; ++j) {
      SharedVector plus = p, minus = p;
      double zp = z0, zm = z0;
      double h;
      if (j < fit_parameter::kNumShared) {
        h = 1e-6 * std::max(std::abs(p[j]), 1e-3);
        plus[j] += h; minus[j] -= h;
      } else {
        h = 1e-8;
        zp += h; zm -= h;
      }
      const auto rp = residuals(plus, zp), rm = residuals(minus, zm);
      double max_abs = 0, max_err = 0;
      for (int i = 0; i < m; ++i) {
        const double numeric = (rp[i] - rm[i]) / (2 * h);
        const double exact = j < fit_parameter::kNumShared ? js[i * fit_parameter::kNumShared + j] : jz[i];
        ASSERT_TRUE(std::isfinite(exact));
        max_abs = std::max(max_abs, std::abs(exact));
        max_err = std::max(max_err, std::abs(numeric - exact));
      }
      EXPECT_LE(max_err, 1e-5 * max_abs + 1e-9) << "n " << n << " column " << j;
    }
  }
}

TEST(LoopResidual, DerivativesFiniteWithZExactlyZero) {
  const SharedVector p = Spring(1.3, 0);
  const LoopData loop = Loop(p, 100);
  auto* functor = new LoopResidual(loop);
  ceres::AutoDiffCostFunction<LoopResidual, ceres::DYNAMIC, fit_parameter::kNumShared, 1> cost(functor, 100);
  std::vector<double> r(100), js(100 * fit_parameter::kNumShared), jz(100);
  const double z0 = 0.0;  // the first interval starts at z = 0 exactly
  const double* params[2] = {p.data(), &z0};
  double* jac[2] = {js.data(), jz.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jac));
  for (double d : js) EXPECT_TRUE(std::isfinite(d));
  for (double d : jz) EXPECT_TRUE(std::isfinite(d));
}

}  // namespace
}  // namespace halfcar
