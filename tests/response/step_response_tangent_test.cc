#include "response/step_response_tangent.h"

#include <complex>
#include <random>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

using cd = std::complex<double>;
using internal::DividedDifferencePartials;
using internal::ExpDividedDifferencePartials;

bool SameBits(const DividedDifferencePartials& x, const DividedDifferencePartials& y) {
  return x.value == y.value && x.da == y.da && x.db == y.db && x.dtau == y.dtau;
}

DividedDifferencePartials Conjugate(DividedDifferencePartials p) {
  p.value = std::conj(p.value);
  p.da = std::conj(p.da);
  p.db = std::conj(p.db);
  p.dtau = std::conj(p.dtau);
  return p;
}

// Exponents as the modes give them: decaying, of any frequency, and pairs close enough for
// the series branch of phi1 and phi1' (|b - a| tau < 0.5).
struct Arguments {
  cd a, b;
  double tau;
};
std::vector<Arguments> SampleArguments() {
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> re(-40.0, -0.05), im(-80.0, 80.0), t(0.001, 0.8),
      near(-0.3, 0.3);
  std::vector<Arguments> out;
  for (int i = 0; i < 400; ++i) {
    const cd a(re(rng), im(rng));
    const double tau = t(rng);
    const cd b = i % 2 ? cd(re(rng), im(rng)) : a + cd(near(rng), near(rng)) / tau;
    out.push_back({a, b, tau});
  }
  return out;
}

// The tangent mirrors W_ff and W_fb by conjugation instead of evaluating the conjugate
// modes' entries; that is exact only if evaluating at conjugate arguments gives the
// conjugate bits, and given exponentials the bits of computed ones.
TEST(ExpDividedDifferencePartials, ConjugateArgumentsGiveTheConjugateBits) {
  for (const Arguments& x : SampleArguments()) {
    const DividedDifferencePartials p = ExpDividedDifferencePartials(x.a, x.b, x.tau);
    EXPECT_TRUE(SameBits(ExpDividedDifferencePartials(std::conj(x.a), std::conj(x.b), x.tau),
                         Conjugate(p)))
        << x.a << " " << x.b << " " << x.tau;
    const cd ea = std::exp(x.a * x.tau), eb = std::conj(std::exp(std::conj(x.b) * x.tau));
    EXPECT_TRUE(SameBits(ExpDividedDifferencePartials(x.a, x.b, x.tau, ea, eb), p))
        << x.a << " " << x.b << " " << x.tau;
  }
}

// Against the closed form W = (e^{a tau} - e^{b tau}) / (a - b) and central differences of
// it (W is analytic in a and b: a real step gives the complex derivative).
TEST(ExpDividedDifferencePartials, AgreeWithCentralDifferencesOfTheClosedForm) {
  auto W = [](cd a, cd b, double tau) { return (std::exp(a * tau) - std::exp(b * tau)) / (a - b); };
  int checked = 0;
  for (const Arguments& x : SampleArguments()) {
    if (std::abs(x.b - x.a) * x.tau < 0.5) continue;  // the closed form cancels there
    ++checked;
    const DividedDifferencePartials p = ExpDividedDifferencePartials(x.a, x.b, x.tau);
    const double scale = std::abs(x.tau * std::exp(x.a * x.tau)) + std::abs(x.tau * std::exp(x.b * x.tau));
    EXPECT_LT(std::abs(p.value - W(x.a, x.b, x.tau)), 1e-13 * scale);
    const double h = 1e-5, ht = 1e-6 * x.tau;
    const cd da = (W(x.a + h, x.b, x.tau) - W(x.a - h, x.b, x.tau)) / (2 * h);
    const cd db = (W(x.a, x.b + h, x.tau) - W(x.a, x.b - h, x.tau)) / (2 * h);
    const cd dtau = (W(x.a, x.b, x.tau + ht) - W(x.a, x.b, x.tau - ht)) / (2 * ht);
    EXPECT_LT(std::abs(p.da - da), 1e-7 * scale * x.tau) << x.a << " " << x.b << " " << x.tau;
    EXPECT_LT(std::abs(p.db - db), 1e-7 * scale * x.tau) << x.a << " " << x.b << " " << x.tau;
    EXPECT_LT(std::abs(p.dtau - dtau), 1e-7 * scale / x.tau) << x.a << " " << x.b << " " << x.tau;
  }
  EXPECT_GT(checked, 150);
}

}  // namespace
}  // namespace halfcar
