// Band-limited equivalent-linear reference against the spectral (white-road) response.
#include "simulation/band_limited_response.h"

#include <cmath>

#include <gtest/gtest.h>

#include "solver/statistical_linearization.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

void CheckAgainstSpectral(const Design& design) {
  const EquivalentLinearSolution lin = SolveEquivalentLinearization(design);
  const double cv = design.road.roughness * design.road.speed;
  const double wc = 2 * M_PI * 100;
  const HalfCarResponse band = BandLimitedHalfCarResponse(design.vehicle, lin.model, lin.gains,
                                                          design.control, design.road, wc);
  const HalfCarResponse wide = BandLimitedHalfCarResponse(design.vehicle, lin.model, lin.gains,
                                                          design.control, design.road, 2e4);
  const Eigen::MatrixXd& P = lin.response.covariance;  // spectral route, white road
  for (int i = 0; i < output::kCount; ++i) {
    // Removing road content can only lower a mean square.
    EXPECT_LE(band.covariance(i, i), wide.covariance(i, i) * (1 + 1e-9)) << i;
    // Tyre deflection and control force keep a 1/w^2 tail (their response to a road step
    // jumps); the others converge faster. Tail above 2e4 rad/s for the tyre: 2 c V / 2e4.
    const double tail = (i == output::kFrontTyreDeflection || i == output::kRearTyreDeflection)
                            ? 2 * cv / 2e4 : 0.0;
    EXPECT_NEAR(wide.covariance(i, i) + tail, P(i, i), 2e-4 * P(i, i)) << i;
  }
  // Above the cut-off the tyre deflection follows the road displacement (the wheel cannot),
  // so the band-limited deficit is about the road's own mean square above w_c, 2 c V / w_c.
  for (int i : {output::kFrontTyreDeflection, output::kRearTyreDeflection}) {
    const double deficit = P(i, i) - band.covariance(i, i);
    EXPECT_NEAR(deficit / (2 * cv / wc), 1.0, 0.05) << i;
  }
}

TEST(BandLimitedResponse, TendsToTheSpectralResponseWithPreview) { CheckAgainstSpectral(testing::SeedDesign(2.0)); }

TEST(BandLimitedResponse, TendsToTheSpectralResponseWithoutPreview) { CheckAgainstSpectral(testing::SeedDesign(0.0)); }

TEST(BandLimitedResponse, TendsToTheSpectralResponsePassive) {
  Design d = testing::SeedDesign(0.0);
  d.control.law = ControlLaw::kPassive;
  CheckAgainstSpectral(d);
}

}  // namespace
}  // namespace halfcar
