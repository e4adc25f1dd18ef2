#include "response/iso2631_weighting.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace halfcar {
namespace {

// |W| rounded to the standard's three digits (ISO 2631-1:1997 Table A.2 / ISO 8041); the
// table's values are also what tests/reference/reference_values.py computes from the
// standard's Annex A filter definitions.
double ThreeDigits(double x) { return std::round(x * 1000.0) / 1000.0; }

TEST(Iso2631Weighting, WkMatchesTheStandardsTable) {
  const std::pair<double, double> table[] = {{0.5, 0.418}, {1, 0.482},    {2, 0.531},
                                             {4, 0.967},   {6.3, 1.054},  {12.5, 0.902},
                                             {31.5, 0.405}, {80, 0.132}};
  for (const auto& [f, w] : table) {
    EXPECT_DOUBLE_EQ(ThreeDigits(std::abs(Iso2631Response(Iso2631Weighting::kWk, f))), w)
        << f << " Hz";
  }
}

TEST(Iso2631Weighting, WeMatchesTheStandardsTable) {
  EXPECT_DOUBLE_EQ(ThreeDigits(std::abs(Iso2631Response(Iso2631Weighting::kWe, 1.0))), 0.880);
}

TEST(Iso2631Weighting, StateSpaceFilterIsTheTransferFunction) {
  for (Iso2631Weighting w : {Iso2631Weighting::kWk, Iso2631Weighting::kWe}) {
    const LinearFilter filter = Iso2631Filter(w);
    EXPECT_EQ(filter.order(), w == Iso2631Weighting::kWk ? 8 : 6);
    EXPECT_EQ(filter.D, 0.0);  // strictly proper: no feedthrough of a jump in acceleration
    for (double f : {0.01, 0.1, 0.4, 1.0, 2.37, 3.35, 12.5, 100.0, 1000.0}) {
      const std::complex<double> direct = Iso2631Response(w, f);
      const std::complex<double> ss = filter.Response(2 * M_PI * f);
      EXPECT_LT(std::abs(ss - direct), 1e-12 * std::abs(direct)) << ToString(w) << " " << f;
    }
    // Stable: every pole in the left half plane.
    const Eigen::VectorXcd poles = filter.A.eigenvalues();
    EXPECT_LT(poles.real().maxCoeff(), 0.0);
  }
}

TEST(Iso2631Weighting, ComfortReactionsFollowAnnexC) {
  EXPECT_EQ(ComfortReaction(0.0), "not uncomfortable");
  EXPECT_EQ(ComfortReaction(0.3149), "not uncomfortable");
  EXPECT_EQ(ComfortReaction(0.315), "a little uncomfortable");
  EXPECT_EQ(ComfortReaction(0.6), "fairly uncomfortable");
  EXPECT_EQ(ComfortReaction(1.0), "uncomfortable");
  EXPECT_EQ(ComfortReaction(1.5), "very uncomfortable");
  EXPECT_EQ(ComfortReaction(2.0), "very uncomfortable");
  EXPECT_EQ(ComfortReaction(2.01), "extremely uncomfortable");
}

}  // namespace
}  // namespace halfcar
