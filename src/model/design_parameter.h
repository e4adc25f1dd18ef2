#pragma once
// The continuous numeric fields of a Design, as directions of differentiation: a parameter
// names one field (of one axle where it has one), DesignTangent builds the unit change of it.
#include <string>
#include <vector>

#include "base/number_rule.h"
#include "model/design.h"

namespace halfcar {

enum class DesignField {
  kSprungMass, kPitchInertia,                                    // vehicle
  kCgDistance, kUnsprungMass, kTyreStiffness, kDamping, kStiffness, kAlpha,  // axle
  kBoucWenA, kBoucWenBeta, kBoucWenGamma, kBoucWenN,             // axle's Bouc–Wen law
  kRoughness, kSpeed,                                            // road
  kPreviewDistance,                                              // control
  kWeightTyreDeflection, kWeightSuspensionStroke, kWeightControlForce,  // axle's LQR weights
  kWeightHeaveAcceleration, kWeightPitchAcceleration,            // body's LQR weights
};
inline constexpr DesignField kLastDesignField = DesignField::kWeightPitchAcceleration;

struct DesignParameter {
  DesignField field = DesignField::kSprungMass;
  int axle = 0;  // 0 front, 1 rear, for the per-axle fields; 0 otherwise

  bool per_axle() const;
  bool operator==(const DesignParameter&) const = default;
};

// The field's value in `design`.
double& ValueOf(Design& design, DesignParameter parameter);
double ValueOf(const Design& design, DesignParameter parameter);

// A Design of derivatives: zero in every field (no change of the design).
Design ZeroDesignTangent();
// A Design of derivatives: zero in every field except `parameter`, which is 1.
Design UnitDesignTangent(DesignParameter parameter);
// Every continuous field (the ones above, for both axles), in a fixed order.
std::vector<DesignParameter> AllDesignParameters();
// "front damping", "road speed", ... for messages.
std::string Describe(DesignParameter parameter);
// The field's SI unit, for axis labels ("N s/m", "-" for dimensionless).
const char* UnitOf(DesignField field);

// The values a spec may give the field (docs/spec.md, "Ranges"): every road vehicle from a
// scale model to a 100 t truck, with margin. The bounds keep the numerics in the double range
// (a mass of 1e-300 kg or a weight of 1e300 leaves the Riccati solver nothing to work with);
// inside them a design that still has no equivalent-linear solution fails with a reason.
NumberRule RangeOf(DesignField field);

}  // namespace halfcar
