#include "response/filtered_response.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "response/half_car_response.h"
#include "response/iso2631_weighting.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

// Weighted body accelerations of the seed half car by the augmented spectral route against
// the frequency-domain integral of |W|^2 |H|^2 with W from the standard's transfer functions.
void ExpectWeightedGramianMatchesFrequencyDomain(const Design& d, const char* label) {
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, g, Ox, Or);
  const int rows[3] = {output::kHeaveAcceleration, output::kPitchAcceleration,
                       output::kPitchAcceleration};
  Eigen::MatrixXd Ox3(3, Ox.cols()), Or3(3, Or.cols());
  for (int i = 0; i < 3; ++i) {
    Ox3.row(i) = Ox.row(rows[i]);
    Or3.row(i) = Or.row(rows[i]);
  }
  const std::vector<LinearFilter> filters = {Iso2631Filter(Iso2631Weighting::kWk),
                                             Iso2631Filter(Iso2631Weighting::kWk),
                                             Iso2631Filter(Iso2631Weighting::kWe)};
  const PreviewClosedLoop loop{g.Ac, g.N, g.S};
  const std::vector<RoadStepHit> hits = HalfCarRoadHits(m, g);
  const Eigen::MatrixXd spectral = FilteredStepResponseGramian(loop, hits, Ox3, Or3, filters);
  // The same with the augmented decomposition assembled from the closed loop's modes.
  const ModalDecomposition loop_modes = Diagonalize(g.Ac);
  const Eigen::MatrixXd assembled =
      FilteredStepResponseGramian(loop, hits, Ox3, Or3, filters, &loop_modes);
  const RowWeights weights = [](double omega) {
    const double f = omega / (2 * M_PI);
    Eigen::VectorXcd w(3);
    w << Iso2631Response(Iso2631Weighting::kWk, f), Iso2631Response(Iso2631Weighting::kWk, f),
        Iso2631Response(Iso2631Weighting::kWe, f);
    return w;
  };
  const Eigen::MatrixXd frequency =
      FrequencyDomainStepResponseGramian(loop, hits, Ox3, Or3, 2e4, weights);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double scale = std::sqrt(spectral(i, i) * spectral(j, j));
      EXPECT_NEAR(spectral(i, j), frequency(i, j), 1e-7 * scale) << label << " " << i << j;
      EXPECT_NEAR(assembled(i, j), frequency(i, j), 1e-7 * scale) << label << " " << i << j;
      EXPECT_NEAR(assembled(i, j), spectral(i, j), 1e-10 * scale) << label << " " << i << j;
    }
  }
  // The weighting removes more than it adds for this car (|Wk| <= 1.06, < 0.5 near the
  // body and wheel-hop modes), and the Gramian is symmetric positive definite.
  const Eigen::MatrixXd plain = SpectralStepResponseGramian(loop, hits, Ox3, Or3);
  EXPECT_LT(spectral(0, 0), plain(0, 0)) << label;
  EXPECT_LT((spectral - spectral.transpose()).norm(), 1e-14 * spectral.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(spectral).eigenvalues().minCoeff(), 0.0);
}

TEST(FilteredStepResponse, IsoWeightedAccelerationsMatchTheFrequencyDomainIntegral) {
  ExpectWeightedGramianMatchesFrequencyDomain(testing::SeedDesign(), "seed, 2 m preview");
  ExpectWeightedGramianMatchesFrequencyDomain(testing::SeedDesign(0.0), "no preview");
  Design passive = testing::SeedDesign();
  passive.control.law = ControlLaw::kPassive;
  ExpectWeightedGramianMatchesFrequencyDomain(passive, "passive");
}

TEST(FilteredStepResponse, AssembledAugmentedModesDiagonalizeTheAugmentedMatrix) {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, g, Ox, Or);
  const LinearFilter wk = Iso2631Filter(Iso2631Weighting::kWk);
  const AugmentedStepResponse a =
      AugmentWithFilters({g.Ac, g.N, g.S}, HalfCarRoadHits(m, g),
                         Ox.middleRows(output::kHeaveAcceleration, 1),
                         Or.middleRows(output::kHeaveAcceleration, 1), {wk});
  const ModalDecomposition filter_modes = Diagonalize(wk.A);
  const ModalDecomposition modes =
      AugmentedModes(Diagonalize(g.Ac), filter_modes, a.loop.Ac.bottomLeftCorner(8, 10));
  const Eigen::MatrixXcd A = a.loop.Ac.cast<std::complex<double>>();
  const Eigen::Index n = A.rows();
  // A V = V Lambda, U V = I, and U A = Lambda U, to round-off.
  EXPECT_LT((A * modes.V - modes.V * modes.lambda.asDiagonal()).norm(), 1e-10 * A.norm() * modes.V.norm());
  EXPECT_LT((modes.U * modes.V - Eigen::MatrixXcd::Identity(n, n)).norm(), 1e-10);
  EXPECT_LT((modes.U * A - modes.lambda.asDiagonal() * modes.U).norm(), 1e-10 * A.norm() * modes.U.norm());
  // A filter pole placed on a closed-loop pole leaves no eigenvector basis: said, not used.
  ModalDecomposition clash = filter_modes;
  clash.lambda[0] = Diagonalize(g.Ac).lambda[0];
  EXPECT_THROW(AugmentedModes(Diagonalize(g.Ac), clash, a.loop.Ac.bottomLeftCorner(8, 10)),
               SolverError);
}

TEST(FilteredStepResponse, UnitFilterLeavesTheGramianUnchanged) {
  // A filter with no states and D = 1 is the identity: the augmented route is the plain one.
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, g, Ox, Or);
  LinearFilter identity;
  identity.A.resize(0, 0);
  identity.B.resize(0);
  identity.C.resize(0);
  identity.D = 1.0;
  const std::vector<LinearFilter> filters(static_cast<size_t>(Ox.rows()), identity);
  const PreviewClosedLoop loop{g.Ac, g.N, g.S};
  const std::vector<RoadStepHit> hits = HalfCarRoadHits(m, g);
  const Eigen::MatrixXd a = FilteredStepResponseGramian(loop, hits, Ox, Or, filters);
  const Eigen::MatrixXd b = SpectralStepResponseGramian(loop, hits, Ox, Or);
  EXPECT_LT((a - b).norm(), 1e-13 * b.norm());
}

// ---------------------------------------------------------------------------------------
// Derivatives: the augmented modes' tangent and the adjoint of the filtered Gramian.

using cd = std::complex<double>;

struct FilteredLoop {
  PreviewClosedLoop loop;
  ModalDecomposition modes;
  std::vector<RoadStepHit> hits;
  Eigen::MatrixXd Ox, Or;  // the filtered rows' inputs: heave, pitch, pitch
};

FilteredLoop SeedFilteredLoop(double preview_distance, bool active) {
  Design d = testing::SeedDesign(preview_distance);
  if (!active) d.control.law = ControlLaw::kPassive;
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  const PreviewLqrGains g = DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed);
  FilteredLoop l;
  l.loop = {g.Ac, g.N, g.S};
  l.modes = Diagonalize(g.Ac);
  l.hits = HalfCarRoadHits(m, g);
  if (g.active && l.hits[0].time == 0.0) l.hits[0].previewed = true;
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, g, Ox, Or);
  const int rows[3] = {output::kHeaveAcceleration, output::kPitchAcceleration,
                       output::kPitchAcceleration};
  l.Ox.resize(3, Ox.cols());
  l.Or.resize(3, Or.cols());
  for (int i = 0; i < 3; ++i) {
    l.Ox.row(i) = Ox.row(rows[i]);
    l.Or.row(i) = Or.row(rows[i]);
  }
  return l;
}

std::vector<LinearFilter> IsoFilters() {
  return {Iso2631Filter(Iso2631Weighting::kWk), Iso2631Filter(Iso2631Weighting::kWk),
          Iso2631Filter(Iso2631Weighting::kWe)};
}

// Three filters with no pole in common (the ISO ones share their band limits, whose repeated
// poles the general forward mode, DifferentiateModes of the augmented matrix, cannot take).
std::vector<LinearFilter> DistinctFilters() {
  return {Series(SecondOrderSection(0, 0, 400, 28, 400), SecondOrderSection(1, 3, 0, 9, 160)),
          SecondOrderSection(0.5, 20, 900, 42, 900),
          Series(SecondOrderSection(0, 1, 0, 5, 60), SecondOrderSection(0, 0, 3000, 70, 3000))};
}

Eigen::MatrixXd Random(std::mt19937& rng, Eigen::Index r, Eigen::Index c, double scale) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j) {
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = scale * normal(rng);
  }
  return m;
}

struct Direction {
  ClosedLoopTangent loop;
  Eigen::MatrixXd dOx, dOr;
};

// Every input changes: Ac, N (on its pattern), S, the hit times (forward only at P_d = 0,
// where the front hit's one-sided derivative is the defined one), Ox, Or.
Direction RandomDirection(std::mt19937& rng, const FilteredLoop& l, bool active) {
  const Eigen::Index n = l.loop.Ac.rows();
  Direction d;
  d.loop.dAc = Random(rng, n, n, 1e-2 * l.loop.Ac.norm() / n);
  if (active) {
    const Eigen::MatrixXd a = Random(rng, n, n, 1e-2 * l.loop.N.norm() / n);
    const Eigen::MatrixXd b = Random(rng, n, n, 1e-2 * l.loop.S.norm() / n);
    d.loop.dN = (a + a.transpose()).cwiseProduct((l.loop.N.array() != 0.0).cast<double>().matrix());
    d.loop.dS = b + b.transpose();
  } else {
    d.loop.dN = d.loop.dS = Eigen::MatrixXd::Zero(n, n);
  }
  std::uniform_real_distribution<double> u(-0.03, 0.05);
  for (const RoadStepHit& h : l.hits) {
    d.loop.dtime.push_back(h.time > 0 ? u(rng) * h.time : (active ? 0.01 : 0.0));
  }
  d.dOx = Random(rng, 3, n, 1e-2 * l.Ox.norm() / n);
  d.dOr = active ? Random(rng, 3, n, 1e-2 * l.Or.norm() / n) : Eigen::MatrixXd::Zero(3, n);
  return d;
}

// FilteredStepResponseGramian at the loop moved by h along d (its modes decomposed afresh).
Eigen::MatrixXd FilteredAt(const FilteredLoop& l, const Direction& d, double h,
                           const std::vector<LinearFilter>& filters) {
  const PreviewClosedLoop loop{l.loop.Ac + h * d.loop.dAc, l.loop.N + h * d.loop.dN,
                               l.loop.S + h * d.loop.dS};
  std::vector<RoadStepHit> hits = l.hits;
  for (std::size_t i = 0; i < hits.size(); ++i) hits[i].time += h * d.loop.dtime[i];
  const ModalDecomposition modes = Diagonalize(loop.Ac);
  const ModalDecomposition filter_modes = FilterModes(filters);
  return FilteredStepResponseGramian(loop, hits, l.Ox + h * d.dOx, l.Or + h * d.dOr, filters,
                                     &modes, &filter_modes);
}

// Richardson-extrapolated central differences (one-sided where a hit sits at t = 0).
Eigen::MatrixXd FilteredDerivative(const FilteredLoop& l, const Direction& d,
                                   const std::vector<LinearFilter>& filters) {
  const double h = 1e-4;
  auto f = [&](double x) { return FilteredAt(l, d, x, filters); };
  const bool one_sided = l.hits[0].time == 0.0 && d.loop.dtime[0] != 0.0;
  if (one_sided) {
    const Eigen::MatrixXd f0 = f(0), f1 = f(h / 2), f2 = f(h), f4 = f(2 * h);
    const Eigen::MatrixXd Dh = (-3 * f0 + 4 * f2 - f4) / (2 * h);
    const Eigen::MatrixXd Dh2 = (-3 * f0 + 4 * f1 - f2) / h;
    return (4 * Dh2 - Dh) / 3;
  }
  const Eigen::MatrixXd Dh = (f(h) - f(-h)) / (2 * h), Dh2 = (f(h / 2) - f(-h / 2)) / h;
  return (4 * Dh2 - Dh) / 3;
}

std::vector<Eigen::MatrixXd> Seeds(std::mt19937& rng) {
  std::vector<Eigen::MatrixXd> seeds(4, Eigen::MatrixXd::Zero(3, 3));
  seeds[0](0, 0) = 1.0;             // Wk heave
  seeds[1](2, 2) = 1.0;             // We pitch
  seeds[2](0, 1) = seeds[2](1, 0) = 0.5;  // the heave-pitch covariance of Wk
  const Eigen::MatrixXd s = Random(rng, 3, 3, 1.0);
  seeds[3] = s + s.transpose();
  return seeds;
}

TEST(DifferentiateAugmentedModes, MatchesRichardsonDifferencesOfTheAssembledModes) {
  // Eigenvalues and the projectors v_k u_k, which do not depend on how each eigenvector is
  // scaled, against central differences of AugmentedModes at a moved closed loop.
  const FilteredLoop l = SeedFilteredLoop(2.0, true);
  std::mt19937 rng(5);
  const std::vector<LinearFilter> filters = IsoFilters();
  const ModalDecomposition filter_modes = FilterModes(filters);
  const AugmentedStepResponse a = AugmentWithFilters(l.loop, l.hits, l.Ox, l.Or, filters);
  const Eigen::Index n = 10, m = a.loop.Ac.rows() - n;
  const Eigen::MatrixXd E = a.loop.Ac.bottomLeftCorner(m, n);
  const Direction d = RandomDirection(rng, l, true);
  const AugmentedStepResponse da = AugmentWithFilters(l.loop, l.hits, d.dOx, d.dOr, filters);
  const Eigen::MatrixXd dE = da.loop.Ac.bottomLeftCorner(m, n);
  const ModalTangent t = DifferentiateAugmentedModes(l.modes, DifferentiateModes(l.modes, d.loop.dAc),
                                                     filter_modes, E, dE);
  auto at = [&](double h) {
    return AugmentedModes(Diagonalize(l.loop.Ac + h * d.loop.dAc), filter_modes, E + h * dE);
  };
  // The random direction moves eigenvalues by up to several hundred per unit step, and the
  // two slow hysteretic modes are 1e-3 1/s apart: h keeps the moves far below that spacing.
  const double h = 1e-6;
  const double kRoundingFactor = 4 * std::numeric_limits<double>::epsilon();
  const ModalDecomposition p1 = at(h), m1 = at(-h), p2 = at(h / 2), m2 = at(-h / 2);
  const ModalDecomposition x = AugmentedModes(l.modes, filter_modes, E);
  double worst_lambda = 0, worst_projector = 0;
  for (Eigen::Index k = 0; k < n + m; ++k) {
    // Modes matched by eigenvalue (the moved decompositions list them in their own order).
    auto find = [&](const ModalDecomposition& md) {
      Eigen::Index best = 0;
      for (Eigen::Index j = 1; j < md.lambda.size(); ++j) {
        if (std::abs(md.lambda[j] - x.lambda[k]) < std::abs(md.lambda[best] - x.lambda[k])) best = j;
      }
      return best;
    };
    auto projector = [&](const ModalDecomposition& md) {
      const Eigen::Index j = find(md);
      return Eigen::MatrixXcd(md.V.col(j) * md.U.row(j));
    };
    auto eigenvalue = [&](const ModalDecomposition& md) { return md.lambda[find(md)]; };
    if (k >= n) {
      // The filters' own modes do not move (and their repeated poles make the projectors of
      // one pole ambiguous): only the eigenvalue is checked.
      EXPECT_EQ(t.dlambda[k], cd(0.0));
      continue;
    }
    const cd dl = (4.0 * (eigenvalue(p2) - eigenvalue(m2)) / h - (eigenvalue(p1) - eigenvalue(m1)) / (2 * h)) / 3.0;
    worst_lambda = std::max(worst_lambda, std::abs(t.dlambda[k] - dl) / std::abs(dl));
    // A backward-stable eigensolver gives each eigenvalue to about eps ||Ac|| (these modes are
    // well conditioned), so the differences carry about eps ||Ac|| / h of rounding: 6e-6 here,
    // above the relative 1e-7 where the derivative is smallest (|d lambda| = 24: 2.4e-6).
    const double rounding = kRoundingFactor * a.loop.Ac.norm() / h;
    EXPECT_NEAR(std::abs(t.dlambda[k] - dl), 0.0, 1e-7 * std::abs(dl) + rounding) << k;
    const Eigen::MatrixXcd dP = (4.0 * (projector(p2) - projector(m2)) / h -
                                 (projector(p1) - projector(m1)) / (2 * h)) / 3.0;
    const Eigen::MatrixXcd exact = t.dV.col(k) * x.U.row(k) + x.V.col(k) * t.dU.row(k);
    worst_projector = std::max(worst_projector, (exact - dP).norm() / dP.norm());
    EXPECT_LT((exact - dP).norm(), 1e-6 * dP.norm()) << k;
  }
  RecordProperty("eigenvalue_rounding", std::to_string(kRoundingFactor * a.loop.Ac.norm() / h));
  RecordProperty("worst_eigenvalue_error", std::to_string(worst_lambda));
  RecordProperty("worst_projector_error", std::to_string(worst_projector));
}

TEST(FilteredGramianAdjoint, ValueIsTheFilteredGramianBitForBit) {
  const FilteredLoop l = SeedFilteredLoop(2.0, true);
  const std::vector<LinearFilter> filters = IsoFilters();
  const ModalDecomposition filter_modes = FilterModes(filters);
  std::vector<RoadStepHit> plain_hits = l.hits;
  const FilteredGramianAdjoint adjoint(l.loop, l.hits, l.Ox, l.Or, filters, l.modes, filter_modes);
  const Eigen::MatrixXd value =
      FilteredStepResponseGramian(l.loop, plain_hits, l.Ox, l.Or, filters, &l.modes, &filter_modes);
  EXPECT_EQ(std::memcmp(adjoint.value().data(), value.data(), sizeof(double) * 9), 0);
}

// Against the forward mode of the augmented closed loop (StepResponseTangent on its 10 + m
// states, with its own modal tangents), to round-off.
void ExpectAdjointMatchesForward(const FilteredLoop& l, bool active, const char* label) {
  std::mt19937 rng(20261222);
  const std::vector<LinearFilter> filters = DistinctFilters();
  const ModalDecomposition filter_modes = FilterModes(filters);
  const AugmentedStepResponse a = AugmentWithFilters(l.loop, l.hits, l.Ox, l.Or, filters);
  const Eigen::Index n = 10, m = a.loop.Ac.rows() - n;
  const ModalDecomposition modes = AugmentedModes(l.modes, filter_modes, a.loop.Ac.bottomLeftCorner(m, n));
  std::vector<Direction> directions;
  std::vector<ClosedLoopTangent> augmented;
  std::vector<Eigen::MatrixXd> dOx, dOr;
  for (int k = 0; k < 3; ++k) {
    directions.push_back(RandomDirection(rng, l, active));
    const Direction& d = directions.back();
    // The augmented system is linear in (Ac, N, S, Ox, Or): its change is the augmentation of
    // the change (the filters' own blocks fixed).
    const AugmentedStepResponse da = AugmentWithFilters(
        {d.loop.dAc, d.loop.dN, d.loop.dS}, l.hits, d.dOx, d.dOr, filters);
    ClosedLoopTangent t;
    t.dAc = da.loop.Ac;
    t.dAc.bottomRightCorner(m, m).setZero();
    t.dN = da.loop.N;
    t.dS = da.loop.S;
    t.dtime = d.loop.dtime;
    augmented.push_back(t);
    dOx.push_back(da.Ox);
    dOx.back().rightCols(m).setZero();
    dOr.push_back(da.Or);
  }
  const StepResponseTangent forward(a.loop, modes, a.hits, augmented);
  const FilteredGramianAdjoint adjoint(l.loop, l.hits, l.Ox, l.Or, filters, l.modes, filter_modes);
  const std::vector<Eigen::MatrixXd> seeds = Seeds(rng);
  const std::vector<ClosedLoopGradient> gradients = adjoint.Gradients(seeds);
  for (std::size_t k = 0; k < directions.size(); ++k) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(directions.size()));
    w[static_cast<Eigen::Index>(k)] = 1.0;
    const Eigen::MatrixXd dG =
        OutputGramianTangent(forward.value(), forward.Combined(w), a.Ox, a.Or, dOx[k], dOr[k]);
    for (std::size_t j = 0; j < seeds.size(); ++j) {
      const double fwd = seeds[j].cwiseProduct(dG).sum();
      const double adj = Contract(gradients[j], directions[k].loop, directions[k].dOx, directions[k].dOr);
      const double scale = seeds[j].cwiseAbs().cwiseProduct(dG.cwiseAbs()).sum();
      EXPECT_NEAR(adj, fwd, 1e-9 * scale) << label << ": direction " << k << ", seed " << j;
    }
  }
}

TEST(FilteredGramianAdjoint, MatchesTheForwardModeOfTheAugmentedLoop) {
  ExpectAdjointMatchesForward(SeedFilteredLoop(2.0, true), true, "seed, 2 m preview");
  ExpectAdjointMatchesForward(SeedFilteredLoop(0.0, true), true, "P_d = 0");
  ExpectAdjointMatchesForward(SeedFilteredLoop(2.0, false), false, "passive");
}

// With the ISO weightings themselves, against Richardson differences of the filtered Gramian.
void ExpectAdjointMatchesDifferences(const FilteredLoop& l, bool active, const char* label) {
  std::mt19937 rng(20261223);
  const std::vector<LinearFilter> filters = IsoFilters();
  const FilteredGramianAdjoint adjoint(l.loop, l.hits, l.Ox, l.Or, filters, l.modes, FilterModes(filters));
  const std::vector<Eigen::MatrixXd> seeds = Seeds(rng);
  const std::vector<ClosedLoopGradient> gradients = adjoint.Gradients(seeds);
  for (int k = 0; k < 3; ++k) {
    const Direction d = RandomDirection(rng, l, active);
    const Eigen::MatrixXd dG = FilteredDerivative(l, d, filters);
    for (std::size_t j = 0; j < seeds.size(); ++j) {
      const double fd = seeds[j].cwiseProduct(dG).sum();
      const double adj = Contract(gradients[j], d.loop, d.dOx, d.dOr);
      const double scale = seeds[j].cwiseAbs().cwiseProduct(dG.cwiseAbs()).sum();
      EXPECT_NEAR(adj, fd, 1e-7 * scale) << label << ": direction " << k << ", seed " << j;
    }
  }
}

TEST(FilteredGramianAdjoint, MatchesRichardsonDifferencesWithTheIsoWeightings) {
  ExpectAdjointMatchesDifferences(SeedFilteredLoop(2.0, true), true, "seed, 2 m preview");
  ExpectAdjointMatchesDifferences(SeedFilteredLoop(0.0, true), true, "P_d = 0");
  ExpectAdjointMatchesDifferences(SeedFilteredLoop(2.0, false), false, "passive");
}

}  // namespace
}  // namespace halfcar
