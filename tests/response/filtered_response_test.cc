#include "response/filtered_response.h"

#include <cmath>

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

}  // namespace
}  // namespace halfcar
