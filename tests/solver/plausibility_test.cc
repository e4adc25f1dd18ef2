// The plausibility warnings at their thresholds (docs/spec.md, "Plausibility warnings"): a
// value just beyond each warns, one just inside does not.
#include "solver/plausibility.h"

#include <cmath>

#include <gtest/gtest.h>

#include "model/iso8608_road_class.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

TEST(Plausibility, SpeedAboveSeventyMetresPerSecondReadsAsKilometresPerHour) {
  EXPECT_EQ(PlausibilityOfValue(DesignField::kSpeed, 70.0), "");
  EXPECT_NE(PlausibilityOfValue(DesignField::kSpeed, std::nextafter(70.0, 71.0)).find("km/h?"), std::string::npos);
  EXPECT_EQ(PlausibilityOfValue(DesignField::kSpeed, 30.0), "");
  EXPECT_EQ(PlausibilityOfValue(DesignField::kDamping, 1e6), "");  // no rule for other fields
}

TEST(Plausibility, RoughnessOutsideTheClassesOrEqualToAGdIsWarnedOf) {
  // Class limits: a factor 2 around the geometric means; c = pi n0^2 Gd(n0).
  const double a_low = M_PI * 0.01 * 8e-6, h_high = M_PI * 0.01 * 524288e-6;
  EXPECT_NE(PlausibilityOfValue(DesignField::kRoughness, 0.99 * a_low).find("below class A's band"), std::string::npos);
  EXPECT_EQ(PlausibilityOfValue(DesignField::kRoughness, 1.01 * a_low), "");
  EXPECT_NE(PlausibilityOfValue(DesignField::kRoughness, 1.01 * h_high).find("beyond class H's band"), std::string::npos);
  EXPECT_EQ(PlausibilityOfValue(DesignField::kRoughness, 0.99 * h_high), "");
  for (const char* name : {"A", "B", "C", "D", "E", "F", "G", "H"}) {
    const double gd = *Iso8608DisplacementPsd(name);
    const std::string w = PlausibilityOfValue(DesignField::kRoughness, gd);
    if (gd < h_high) {
      EXPECT_NE(w.find(std::string("class ") + name + "'s Gd(n0)"), std::string::npos) << name << ": " << w;
    } else {
      EXPECT_NE(w.find("beyond class H's band"), std::string::npos) << name << ": " << w;  // G's and H's Gd
    }
    // The class's own c is no mistake; neither is a value 1 % off its Gd.
    EXPECT_EQ(PlausibilityOfValue(DesignField::kRoughness, *Iso8608Roughness(name)), "") << name;
    if (1.01 * gd < h_high) {
      EXPECT_EQ(PlausibilityOfValue(DesignField::kRoughness, 1.01 * gd), "") << name;
    }
  }
}

TEST(Plausibility, AClassGivenByNameIsNoRoughnessToCheck) {
  Design design = testing::SeedDesign();
  design.road.iso8608_class = "H";
  design.road.roughness = *Iso8608Roughness("H");
  EXPECT_TRUE(InputPlausibility(design).empty());
  design.road.speed = 100;
  EXPECT_EQ(InputPlausibility(design).size(), 1u);
}

TEST(Plausibility, ResultsAreCheckedAgainstTheirThresholds) {
  Design design = testing::SeedDesign();
  design.vehicle.rear.rattle_space = 0.002;  // a third of the rms rear stroke
  const DesignEvaluation e = EvaluateDesign(design, {});
  const std::vector<std::string> w = PlausibilityWarnings(design, e);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("rear suspension stroke beyond its rattle space ", 0), 0u) << w[0];
  EXPECT_TRUE(PlausibilityWarnings(testing::SeedDesign(), EvaluateDesign(testing::SeedDesign(), {})).empty());
}

}  // namespace
}  // namespace halfcar
