#include "linearization/gaussian_bouc_wen.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <random>
#include <vector>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <gtest/gtest.h>

#include "support/richardson.h"

namespace halfcar {
namespace {

// Direct Gaussian expectation of dg/dv and dg/dz in polar coordinates: with xi, eta iid
// N(0,1), z = sz xi, v = sv (rho xi + sqrt(1 - rho^2) eta), xi = r cos(phi), eta = r sin(phi).
// Both derivatives are homogeneous of degree n in r, so E = E[r^n] (1/2pi) int f(phi) dphi,
// E[r^n] = 2^(n/2) Gamma(1 + n/2), and the angular integral is done adaptively between the
// kinks (zeros of z and of v).
struct Expectations {
  double C, K;
};

Expectations DirectExpectation(const BoucWenParameters& p, double sv, double sz, double rho) {
  const double n = p.n;
  const double c = std::sqrt(1 - rho * rho);
  auto v_of = [&](double phi) { return sv * (rho * std::cos(phi) + c * std::sin(phi)); };
  auto z_of = [&](double phi) { return sz * std::cos(phi); };
  auto sgn = [](double x) { return double((x > 0) - (x < 0)); };
  // Angular parts at r = 1 (the constant A is added separately).
  auto dgdv = [&](double phi) {
    const double z = z_of(phi), v = v_of(phi);
    return -p.beta * std::pow(std::abs(z), n) - p.gamma * sgn(v) * sgn(z) * std::pow(std::abs(z), n);
  };
  auto dgdz = [&](double phi) {
    const double z = z_of(phi), v = v_of(phi);
    return -p.gamma * std::abs(v) * n * std::pow(std::abs(z), n - 1) -
           p.beta * n * std::pow(std::abs(z), n - 1) * sgn(z) * v;
  };
  std::vector<double> breaks = {0.0, M_PI / 2, 3 * M_PI / 2, 2 * M_PI};
  const double phi_v = std::atan2(-rho, c);  // v = 0
  for (double b : {phi_v, phi_v + M_PI, phi_v + 2 * M_PI, phi_v - M_PI}) {
    if (b > 0 && b < 2 * M_PI) breaks.push_back(b);
  }
  std::sort(breaks.begin(), breaks.end());
  double Iv = 0, Iz = 0;
  for (size_t i = 0; i + 1 < breaks.size(); ++i) {
    using GK = boost::math::quadrature::gauss_kronrod<double, 31>;
    Iv += GK::integrate(dgdv, breaks[i], breaks[i + 1], 15, 1e-14);
    Iz += GK::integrate(dgdz, breaks[i], breaks[i + 1], 15, 1e-14);
  }
  const double radial = std::pow(2.0, 0.5 * n) * boost::math::tgamma(1 + 0.5 * n);
  return {p.A + radial * Iv / (2 * M_PI), radial * Iz / (2 * M_PI)};
}

struct Case {
  double n, rho;
};

class GaussianBoucWenTest : public ::testing::TestWithParam<Case> {};

TEST_P(GaussianBoucWenTest, ClosedFormMatchesDirectExpectation) {
  const Case cs = GetParam();
  const BoucWenParameters p{1.5, 0.7, 0.4, cs.n};
  const double sv = 0.23, sz = 0.012;
  const LinearizedHysteresis closed = LinearizeBoucWen(p, {sv, sz, cs.rho});
  const Expectations direct = DirectExpectation(p, sv, sz, cs.rho);
  // Scale of each coefficient's nonlinear part, for a meaningful relative tolerance.
  const double c_scale = std::abs(direct.C - p.A) + 1e-300;
  const double k_scale = std::abs(direct.K) + 1e-300;
  EXPECT_NEAR(closed.C, direct.C, 1e-9 * c_scale) << "n " << cs.n << " rho " << cs.rho;
  EXPECT_NEAR(closed.K, direct.K, 1e-9 * k_scale) << "n " << cs.n << " rho " << cs.rho;
}

INSTANTIATE_TEST_SUITE_P(
    ExponentsAndCorrelations, GaussianBoucWenTest,
    ::testing::Values(Case{1, 0.6}, Case{1, -0.6}, Case{1.5, 0.35}, Case{1.5, -0.8},
                      Case{2, 0.5}, Case{2, -0.25}, Case{3, 0.9}, Case{3, -0.45},
                      Case{1.5, 0.0}, Case{2.5, 0.7}));

TEST(GaussianBoucWen, GeneralFormulaAtUnitExponentEqualsTheN1Shortcut) {
  // The n = 1 shortcut is taken exactly at n = 1; just above, the general formula must agree.
  const BoucWenParameters p1{1.5, 0.5, 0.5, 1.0};
  BoucWenParameters pn = p1;
  pn.n = 1.0 + 1e-9;
  for (double rho : {-0.9, -0.3, 0.2, 0.7}) {
    const auto a = LinearizeBoucWen(p1, {0.2, 0.01, rho});
    const auto b = LinearizeBoucWen(pn, {0.2, 0.01, rho});
    EXPECT_NEAR(a.C, b.C, 1e-8);
    EXPECT_NEAR(a.K, b.K, 1e-8 * std::abs(a.K));
  }
}

TEST(GaussianBoucWen, SineIntegralMatchesQuadratureForBothSignsOfRho) {
  for (double n : {1.0, 1.5, 2.0, 3.0}) {
    for (double rho : {-0.95, -0.4, 0.1, 0.6, 0.99}) {
      const double l = std::atan2(std::sqrt(1 - rho * rho), rho);
      auto f = [n](double t) { return std::pow(std::sin(t), n); };
      const double direct =
          2 * boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, l, M_PI / 2, 15,
                                                                             1e-14);
      EXPECT_NEAR(BoucWenSineIntegral(n, rho), direct, 1e-12) << n << " " << rho;
    }
  }
}

TEST(GaussianBoucWen, SineIntegralInDoubleAgreesWithTheLongDoubleEvaluation) {
  // The closure evaluates Boost's special functions in double precision (10x faster than the
  // default promotion to long double): over the exponents of docs/method.md §11 and the whole
  // range of rho that costs a few ulp, not digits.
  double worst = 0.0;
  for (double n = 1.0; n <= 4.0; n += 0.125) {
    for (double rho = -1.0; rho <= 1.0; rho += 1.0 / 64) {
      const double a = 0.5 * (n + 1.0);
      const double promoted = boost::math::beta(a, 0.5) * boost::math::ibeta(0.5, a, rho * rho);
      const double value = BoucWenSineIntegral(n, rho);
      ASSERT_EQ(std::signbit(value), rho < 0.0) << n << " " << rho;
      if (promoted != 0.0) worst = std::max(worst, std::abs(std::abs(value) / promoted - 1.0));
    }
  }
  EXPECT_LT(worst, 4e-15);  // 1.8e-15 measured
}

TEST(GaussianBoucWen, MonteCarloSamplingAgreesForNonIntegerExponent) {
  // A third, crude route: sample mean of dg/dv, dg/dz over 2e6 Gaussian draws.
  const BoucWenParameters p{1.2, 0.3, 0.9, 1.5};
  const double sv = 0.3, sz = 0.02, rho = -0.4;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  double sC = 0, sK = 0, sC2 = 0, sK2 = 0;
  const int N = 2000000;
  for (int i = 0; i < N; ++i) {
    const double xi = g(rng), eta = g(rng);
    const double z = sz * xi, v = sv * (rho * xi + std::sqrt(1 - rho * rho) * eta);
    const double az = std::abs(z), sz_ = (z > 0) - (z < 0), sv_ = (v > 0) - (v < 0);
    const double dC = p.A - p.beta * std::pow(az, p.n) - p.gamma * sv_ * sz_ * std::pow(az, p.n);
    const double dK = -p.gamma * std::abs(v) * p.n * std::pow(az, p.n - 1) -
                      p.beta * p.n * std::pow(az, p.n - 1) * sz_ * v;
    sC += dC;
    sK += dK;
    sC2 += dC * dC;
    sK2 += dK * dK;
  }
  const auto lin = LinearizeBoucWen(p, {sv, sz, rho});
  // Five standard errors of the sample means.
  const double seC = std::sqrt((sC2 / N - (sC / N) * (sC / N)) / N);
  const double seK = std::sqrt((sK2 / N - (sK / N) * (sK / N)) / N);
  EXPECT_NEAR(sC / N, lin.C, 5 * seC);
  EXPECT_NEAR(sK / N, lin.K, 5 * seK);
}

TEST(GaussianBoucWen, PaperUnitExponentFormulaFromTheNotes) {
  // docs/method.md §2: C = A - sqrt(2/pi)(gamma E[vz]/s_v + beta s_z),
  //                     K = -sqrt(2/pi)(gamma s_v + beta E[vz]/s_z).
  const BoucWenParameters p{1.5, 0.5, 0.5, 1.0};
  const double sv = 0.2275, sz = 0.01195, rho = 0.31;
  const double Evz = rho * sv * sz, c = std::sqrt(2 / M_PI);
  const auto lin = LinearizeBoucWen(p, {sv, sz, rho});
  EXPECT_NEAR(lin.C, p.A - c * (p.gamma * Evz / sv + p.beta * sz), 1e-15);
  EXPECT_NEAR(lin.K, -c * (p.gamma * sv + p.beta * Evz / sz), 1e-15);
}

// LinearizeBoucWenJacobian column by column against Richardson differences of
// LinearizeBoucWen in that argument alone. Steps of 1e-3 of each argument (of 1 for rho = 0).
struct JacobianCase {
  const char* name;
  BoucWenParameters law;
  GaussianStrokeStatistics statistics;
};
void PrintTo(const JacobianCase& c, std::ostream* os) { *os << c.name; }

class LinearizationJacobianTest : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(LinearizationJacobianTest, MatchesRichardsonDifferencesInEveryArgument) {
  const JacobianCase cs = GetParam();
  const BoucWenParameters& p = cs.law;
  const GaussianStrokeStatistics& s = cs.statistics;
  const LinearizationJacobian J = LinearizeBoucWenJacobian(p, s);
  Eigen::Matrix<double, 2, 7> jacobian;
  jacobian << J.statistics, J.law;
  const char* names[7] = {"sigma_v", "sigma_z", "rho", "A", "beta", "gamma", "n"};
  // (C, K) with argument k moved by t.
  auto coefficients = [&](int k, double t) {
    BoucWenParameters q = p;
    GaussianStrokeStatistics r = s;
    double* x[7] = {&r.velocity_std, &r.z_std, &r.correlation, &q.A, &q.beta, &q.gamma, &q.n};
    *x[k] += t;
    const LinearizedHysteresis c = LinearizeBoucWen(q, r);
    return Eigen::Vector2d(c.C, c.K);
  };
  const double value[7] = {s.velocity_std, s.z_std, s.correlation, p.A, p.beta, p.gamma, p.n};
  for (int k = 0; k < 7; ++k) {
    const Eigen::Vector2d exact = jacobian.col(k);
    const double h = 1e-3 * (value[k] != 0.0 ? std::abs(value[k]) : 1.0);
    const Eigen::Vector2d fd =
        testing::RichardsonAlong([&](double t) { return coefficients(k, t); }, h);
    // To 1e-7 of the column's largest entry (2e-9 the worst measured: n = 3, where C differs
    // from A by 1e-6 and its rounding over the step is what is left) and every entry above
    // 1e-6 of it to 1e-4 of itself (3e-7 measured).
    const testing::Disagreement e = testing::Compare(exact, fd, 1e-6);
    EXPECT_LT(e.on_scale, 1e-7) << cs.name << ": d(C, K)/d " << names[k] << " exact "
                                << exact.transpose() << ", differences " << fd.transpose();
    EXPECT_LT(e.on_entry, 1e-4) << cs.name << ": d" << (e.row == 0 ? "C" : "K") << "/d " << names[k]
                                << " exact " << exact(e.row) << ", differences " << fd(e.row);
  }
}

// The seed vehicle's law and stroke statistics, both signs of rho and rho = 0, n from 1 to 4,
// hysteresis from weak (beta |z|^n 1e-6 of A at n = 3) to strong, rho close to 1.
INSTANTIATE_TEST_SUITE_P(
    LawsAndStatistics, LinearizationJacobianTest,
    ::testing::Values(JacobianCase{"seed", {1.5, 0.5, 0.5, 1.0}, {0.2275, 0.01195, 0.31}},
                      JacobianCase{"n 1 rho < 0", {1.5, 0.7, 0.4, 1.0}, {0.23, 0.012, -0.6}},
                      JacobianCase{"n 1.05 rho 0.97", {1.5, 0.5, 0.9, 1.05}, {0.2, 0.01, 0.97}},
                      JacobianCase{"n 1.5 rho < 0", {1.5, 0.7, 0.4, 1.5}, {0.23, 0.012, -0.8}},
                      JacobianCase{"n 1.5 rho 0", {1.5, 0.7, 0.4, 1.5}, {0.23, 0.012, 0.0}},
                      JacobianCase{"n 2 strong", {1.2, 30, 60, 2.0}, {0.3, 0.02, 0.5}},
                      JacobianCase{"n 2.5", {0.8, 200, 5, 2.5}, {0.1, 0.05, -0.3}},
                      JacobianCase{"n 3", {1.5, 0.7, 0.4, 3.0}, {0.23, 0.012, 0.9}},
                      JacobianCase{"n 4 rho -0.95", {1.0, 1000, 100, 4.0}, {0.5, 0.1, -0.95}}));

}  // namespace
}  // namespace halfcar
