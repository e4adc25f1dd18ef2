// The ranges a design spec accepts (RangeOf, docs/spec.md "Ranges"): a value just outside is
// bad input naming the path and the range; the seed design with any one field at either end
// of its range still solves, or fails only as a saturated Bouc–Wen law (a physical reason).
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "model/design_parameter.h"
#include "report/documents.h"

namespace halfcar {
namespace {

using nlohmann::json;

json SeedSpec() {
  std::ifstream in(std::string(HALFCAR_SOURCE_DIR) + "/studies/seed_vehicle.json");
  return json::parse(in);
}

struct Field {
  const char* pointer;
  DesignField field;
};

// One spec field per DesignField (front axle for the per-axle ones; rear is read alike).
const Field kFields[] = {
    {"/vehicle/sprung_mass", DesignField::kSprungMass},
    {"/vehicle/pitch_inertia", DesignField::kPitchInertia},
    {"/vehicle/front/cg_distance", DesignField::kCgDistance},
    {"/vehicle/front/unsprung_mass", DesignField::kUnsprungMass},
    {"/vehicle/front/tyre_stiffness", DesignField::kTyreStiffness},
    {"/vehicle/front/damping", DesignField::kDamping},
    {"/vehicle/front/stiffness", DesignField::kStiffness},
    {"/vehicle/front/alpha", DesignField::kAlpha},
    {"/vehicle/front/bouc_wen/A", DesignField::kBoucWenA},
    {"/vehicle/front/bouc_wen/beta", DesignField::kBoucWenBeta},
    {"/vehicle/front/bouc_wen/gamma", DesignField::kBoucWenGamma},
    {"/vehicle/front/bouc_wen/n", DesignField::kBoucWenN},
    {"/road/roughness", DesignField::kRoughness},
    {"/road/speed", DesignField::kSpeed},
    {"/control/preview_distance", DesignField::kPreviewDistance},
    {"/control/weights/front/tyre_deflection", DesignField::kWeightTyreDeflection},
    {"/control/weights/front/suspension_stroke", DesignField::kWeightSuspensionStroke},
    {"/control/weights/front/control_force", DesignField::kWeightControlForce},
};

// "" if the design evaluates; the message otherwise.
std::string Outcome(const json& spec, int* exit_code) {
  try {
    EvaluateDocument(spec, "");
    *exit_code = 0;
    return "";
  } catch (const InputError& e) {
    *exit_code = 2;
    return e.what();
  } catch (const SolverError& e) {
    *exit_code = 3;
    return e.what();
  }
}

TEST(DesignRange, ValuesJustOutsideAreBadInputNamingPathAndRange) {
  for (const Field& f : kFields) {
    const NumberRule rule = RangeOf(f.field);
    ASSERT_TRUE(std::isfinite(rule.upper)) << f.pointer << ": every field has an upper bound";
    for (double outside : {rule.upper * 1.5 + 1.0, rule.lower - std::abs(rule.lower) - 1.0}) {
      json spec = SeedSpec();
      spec[json::json_pointer(f.pointer)] = outside;
      int code = 0;
      const std::string message = Outcome(spec, &code);
      EXPECT_EQ(code, 2) << f.pointer << " = " << outside << ": " << message;
      EXPECT_EQ(message.rfind(std::string(f.pointer) + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(rule.Describe()), std::string::npos) << message;
    }
  }
}

TEST(DesignRange, TheSeedDesignSolvesWithAnyOneFieldAtEitherEndOfItsRange) {
  int solved = 0, saturated = 0;
  for (const Field& f : kFields) {
    const NumberRule rule = RangeOf(f.field);
    // An open end is approached to within a factor (1e-6 of the seed's value).
    const double seed_value = SeedSpec()[json::json_pointer(f.pointer)].get<double>();
    double lower = rule.lower_open ? rule.lower + 1e-6 * std::abs(seed_value) : rule.lower;
    // beta and gamma also obey beta + gamma >= 0: their low end is minus the other (0.5).
    if (f.field == DesignField::kBoucWenBeta || f.field == DesignField::kBoucWenGamma) {
      lower = -0.5;
    }
    for (double value : {lower, rule.upper}) {
      json spec = SeedSpec();
      spec[json::json_pointer(f.pointer)] = value;
      int code = 0;
      const std::string message = Outcome(spec, &code);
      if (code == 0) {
        ++solved;
        continue;
      }
      // The only failure allowed at a corner is the physical one.
      EXPECT_EQ(code, 3) << f.pointer << " = " << value << ": " << message;
      EXPECT_NE(message.find("saturates"), std::string::npos)
          << f.pointer << " = " << value << ": " << message;
      ++saturated;
    }
  }
  EXPECT_EQ(solved + saturated, 2 * static_cast<int>(std::size(kFields)));
  EXPECT_LE(saturated, 4);  // beta or gamma at +1e100, A near 0
}

}  // namespace
}  // namespace halfcar
