#include "response/step_response_tangent.h"

#include <complex>
#include <random>

#include <gtest/gtest.h>

#include "control/preview_lqr.h"
#include "response/half_car_response.h"
#include "support/seed_vehicle.h"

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


// ---------------------------------------------------------------------------------------
// The adjoint (SpectralGramianAdjoint) against the forward mode (StepResponseTangent): for
// any direction and seed, the contraction of the adjoint's gradient with the direction is
// tr(Gbar dG) of the forward tangent. Directions are random (every input of the closed loop
// changes: Ac, N, S, the hit times and the output maps), so that no term of either pass can
// be left out unnoticed.

struct Loop {
  PreviewClosedLoop loop;
  ModalDecomposition modes;
  std::vector<RoadStepHit> hits;
  Eigen::MatrixXd Ox, Or;
};

Loop SeedLoop(double preview_distance, bool active, bool wheelbase_preview = true) {
  Design d = testing::SeedDesign(preview_distance);
  if (!active) d.control.law = ControlLaw::kPassive;
  d.control.wheelbase_preview = wheelbase_preview;
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  Loop l;
  l.loop = {g.Ac, g.N, g.S};
  l.modes = Diagonalize(g.Ac);
  l.hits = HalfCarRoadHits(m, g);
  // At P_d = 0 the front hit is previewed at a vanishing time (the one-sided derivative).
  if (g.active && l.hits[0].time == 0.0) l.hits[0].previewed = true;
  HalfCarOutputMatrices(d.vehicle, g, l.Ox, l.Or);
  return l;
}

Eigen::MatrixXd RandomMatrix(std::mt19937& rng, Eigen::Index r, Eigen::Index c, double scale) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j) {
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = scale * normal(rng);
  }
  return m;
}

struct RandomDirection {
  ClosedLoopTangent loop;
  Eigen::MatrixXd dOx, dOr;
};

RandomDirection MakeDirection(std::mt19937& rng, const Loop& l, bool active, bool times) {
  const Eigen::Index n = l.loop.Ac.rows();
  RandomDirection d;
  d.loop.dAc = RandomMatrix(rng, n, n, 1e-2 * l.loop.Ac.norm() / n);
  if (active) {
    const Eigen::MatrixXd a = RandomMatrix(rng, n, n, 1e-2 * l.loop.N.norm() / n);
    const Eigen::MatrixXd b = RandomMatrix(rng, n, n, 1e-2 * l.loop.S.norm() / n);
    // N and S keep their pattern (N = B R^-1 B' lives on the velocity rows and columns).
    d.loop.dN = (a + a.transpose()).cwiseProduct((l.loop.N.array() != 0.0).cast<double>().matrix());
    d.loop.dS = b + b.transpose();
  } else {
    d.loop.dN = d.loop.dS = Eigen::MatrixXd::Zero(n, n);
  }
  std::uniform_real_distribution<double> u(-0.02, 0.05);
  for (const RoadStepHit& h : l.hits) d.loop.dtime.push_back(times ? u(rng) * (h.time > 0 ? h.time : 1.0) : 0.0);
  if (times && l.hits[0].time == 0.0) d.loop.dtime[0] = std::abs(d.loop.dtime[0]);  // one-sided
  d.dOx = RandomMatrix(rng, l.Ox.rows(), n, 1e-2 * l.Ox.norm() / n);
  d.dOr = active ? RandomMatrix(rng, l.Or.rows(), n, 1e-2 * l.Or.norm() / n)
                 : Eigen::MatrixXd::Zero(l.Or.rows(), n);
  return d;
}

void ExpectAdjointMatchesForward(const Loop& l, bool active, const char* label) {
  std::mt19937 rng(20261221);
  std::vector<RandomDirection> directions;
  std::vector<ClosedLoopTangent> loop_directions;
  for (int k = 0; k < 4; ++k) {
    directions.push_back(MakeDirection(rng, l, active, k != 1));
    loop_directions.push_back(directions.back().loop);
  }
  const StepResponseTangent forward(l.loop, l.modes, l.hits, loop_directions);
  const SpectralGramianAdjoint adjoint(l.loop, l.modes, l.hits, l.Ox, l.Or);
  const Eigen::MatrixXd value = OutputGramian(forward.value(), l.Ox, l.Or);
  EXPECT_LT((adjoint.value() - value).norm(), 1e-9 * value.norm()) << label;
  // Seeds: one output's variance, a covariance, a dense random symmetric one.
  std::vector<Eigen::MatrixXd> seeds(3, Eigen::MatrixXd::Zero(l.Ox.rows(), l.Ox.rows()));
  seeds[0](0, 0) = 1.0;
  seeds[1](2, 10) = seeds[1](10, 2) = 0.5;
  const Eigen::MatrixXd s = RandomMatrix(rng, l.Ox.rows(), l.Ox.rows(), 1.0);
  seeds[2] = s + s.transpose();
  const std::vector<ClosedLoopGradient> gradients = adjoint.Gradients(seeds);
  for (std::size_t k = 0; k < directions.size(); ++k) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(directions.size()));
    w[static_cast<Eigen::Index>(k)] = 1.0;
    const Eigen::MatrixXd dG = OutputGramianTangent(forward.value(), forward.Combined(w), l.Ox,
                                                    l.Or, directions[k].dOx, directions[k].dOr);
    for (std::size_t j = 0; j < seeds.size(); ++j) {
      const double fwd = seeds[j].cwiseProduct(dG).sum();
      const double adj = Contract(gradients[j], directions[k].loop, directions[k].dOx, directions[k].dOr);
      // Against the size of the terms that make up the contraction.
      const double scale = seeds[j].cwiseAbs().cwiseProduct(dG.cwiseAbs()).sum();
      EXPECT_NEAR(adj, fwd, 1e-9 * scale) << label << ": direction " << k << ", seed " << j;
    }
  }
}

TEST(SpectralGramianAdjoint, MatchesTheForwardModeAlongRandomDirections) {
  ExpectAdjointMatchesForward(SeedLoop(2.0, true), true, "seed, 2 m preview");
  ExpectAdjointMatchesForward(SeedLoop(0.0, true), true, "P_d = 0");
  ExpectAdjointMatchesForward(SeedLoop(0.0, true, false), true, "plain LQR");
  ExpectAdjointMatchesForward(SeedLoop(10.0, true), true, "10 m preview");
  ExpectAdjointMatchesForward(SeedLoop(2.0, false), false, "passive");
}

}  // namespace
}  // namespace halfcar
