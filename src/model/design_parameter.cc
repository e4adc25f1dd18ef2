#include "model/design_parameter.h"

#include "model/bouc_wen.h"

namespace halfcar {

namespace {

AxleParameters& AxleOf(Design& d, int axle) { return axle == 0 ? d.vehicle.front : d.vehicle.rear; }
AxleWeights& WeightsOf(Design& d, int axle) { return axle == 0 ? d.control.front : d.control.rear; }

}  // namespace

Design ZeroDesignTangent() {
  Design d;
  for (AxleParameters* a : {&d.vehicle.front, &d.vehicle.rear}) {
    *a = AxleParameters{};
    a->cg_distance = a->unsprung_mass = a->tyre_stiffness = a->damping = a->stiffness = 0;
    a->alpha = 0;
    a->bouc_wen = {0, 0, 0, 0};
  }
  d.vehicle.sprung_mass = d.vehicle.pitch_inertia = 0;
  d.road.roughness = d.road.speed = 0;
  d.control.preview_distance = 0;
  d.control.front = d.control.rear = {0, 0, 0};
  d.control.body = {0, 0};
  d.health.exposure_hours = 0;
  return d;
}

bool DesignParameter::per_axle() const {
  switch (field) {
    case DesignField::kSprungMass:
    case DesignField::kPitchInertia:
    case DesignField::kRoughness:
    case DesignField::kSpeed:
    case DesignField::kPreviewDistance:
    case DesignField::kWeightHeaveAcceleration:
    case DesignField::kWeightPitchAcceleration:
      return false;
    default:
      return true;
  }
}

double& ValueOf(Design& d, DesignParameter p) {
  switch (p.field) {
    case DesignField::kSprungMass: return d.vehicle.sprung_mass;
    case DesignField::kPitchInertia: return d.vehicle.pitch_inertia;
    case DesignField::kCgDistance: return AxleOf(d, p.axle).cg_distance;
    case DesignField::kUnsprungMass: return AxleOf(d, p.axle).unsprung_mass;
    case DesignField::kTyreStiffness: return AxleOf(d, p.axle).tyre_stiffness;
    case DesignField::kDamping: return AxleOf(d, p.axle).damping;
    case DesignField::kStiffness: return AxleOf(d, p.axle).stiffness;
    case DesignField::kAlpha: return AxleOf(d, p.axle).alpha;
    case DesignField::kBoucWenA: return AxleOf(d, p.axle).bouc_wen.A;
    case DesignField::kBoucWenBeta: return AxleOf(d, p.axle).bouc_wen.beta;
    case DesignField::kBoucWenGamma: return AxleOf(d, p.axle).bouc_wen.gamma;
    case DesignField::kBoucWenN: return AxleOf(d, p.axle).bouc_wen.n;
    case DesignField::kRoughness: return d.road.roughness;
    case DesignField::kSpeed: return d.road.speed;
    case DesignField::kPreviewDistance: return d.control.preview_distance;
    case DesignField::kWeightTyreDeflection: return WeightsOf(d, p.axle).tyre_deflection;
    case DesignField::kWeightSuspensionStroke: return WeightsOf(d, p.axle).suspension_stroke;
    case DesignField::kWeightControlForce: return WeightsOf(d, p.axle).control_force;
    case DesignField::kWeightHeaveAcceleration: return d.control.body.heave_acceleration;
    case DesignField::kWeightPitchAcceleration: return d.control.body.pitch_acceleration;
  }
  return d.vehicle.sprung_mass;
}

double ValueOf(const Design& d, DesignParameter p) { return ValueOf(const_cast<Design&>(d), p); }

Design UnitDesignTangent(DesignParameter p) {
  Design d = ZeroDesignTangent();
  ValueOf(d, p) = 1.0;
  return d;
}

std::vector<DesignParameter> AllDesignParameters() {
  using F = DesignField;
  std::vector<DesignParameter> all = {{F::kSprungMass, 0}, {F::kPitchInertia, 0}};
  for (int axle = 0; axle < 2; ++axle) {
    for (F f : {F::kCgDistance, F::kUnsprungMass, F::kTyreStiffness, F::kDamping, F::kStiffness,
                F::kAlpha, F::kBoucWenA, F::kBoucWenBeta, F::kBoucWenGamma, F::kBoucWenN}) {
      all.push_back({f, axle});
    }
  }
  all.push_back({F::kRoughness, 0});
  all.push_back({F::kSpeed, 0});
  all.push_back({F::kPreviewDistance, 0});
  for (int axle = 0; axle < 2; ++axle) {
    for (F f : {F::kWeightTyreDeflection, F::kWeightSuspensionStroke, F::kWeightControlForce}) {
      all.push_back({f, axle});
    }
  }
  all.push_back({F::kWeightHeaveAcceleration, 0});
  all.push_back({F::kWeightPitchAcceleration, 0});
  return all;
}

std::string Describe(DesignParameter p) {
  const std::string axle = p.axle == 0 ? "front " : "rear ";
  switch (p.field) {
    case DesignField::kSprungMass: return "sprung mass";
    case DesignField::kPitchInertia: return "pitch inertia";
    case DesignField::kCgDistance: return axle + "cg distance";
    case DesignField::kUnsprungMass: return axle + "unsprung mass";
    case DesignField::kTyreStiffness: return axle + "tyre stiffness";
    case DesignField::kDamping: return axle + "damping";
    case DesignField::kStiffness: return axle + "stiffness";
    case DesignField::kAlpha: return axle + "alpha";
    case DesignField::kBoucWenA: return axle + "Bouc-Wen A";
    case DesignField::kBoucWenBeta: return axle + "Bouc-Wen beta";
    case DesignField::kBoucWenGamma: return axle + "Bouc-Wen gamma";
    case DesignField::kBoucWenN: return axle + "Bouc-Wen n";
    case DesignField::kRoughness: return "road roughness";
    case DesignField::kSpeed: return "road speed";
    case DesignField::kPreviewDistance: return "preview distance";
    case DesignField::kWeightTyreDeflection: return axle + "tyre deflection weight";
    case DesignField::kWeightSuspensionStroke: return axle + "suspension stroke weight";
    case DesignField::kWeightControlForce: return axle + "control force weight";
    case DesignField::kWeightHeaveAcceleration: return "heave acceleration weight";
    case DesignField::kWeightPitchAcceleration: return "pitch acceleration weight";
  }
  return "?";
}

const char* UnitOf(DesignField field) {
  switch (field) {
    case DesignField::kSprungMass: return "kg";
    case DesignField::kPitchInertia: return "kg m²";
    case DesignField::kCgDistance: return "m";
    case DesignField::kUnsprungMass: return "kg";
    case DesignField::kTyreStiffness: return "N/m";
    case DesignField::kDamping: return "N s/m";
    case DesignField::kStiffness: return "N/m";
    case DesignField::kAlpha: return "-";
    case DesignField::kBoucWenA: return "-";
    case DesignField::kBoucWenBeta: return "m^-n";
    case DesignField::kBoucWenGamma: return "m^-n";
    case DesignField::kBoucWenN: return "-";
    case DesignField::kRoughness: return "m";
    case DesignField::kSpeed: return "m/s";
    case DesignField::kPreviewDistance: return "m";
    // The LQR weights multiply squared deflections (m²) and forces (N²) in the cost.
    case DesignField::kWeightTyreDeflection: return "1/m²";
    case DesignField::kWeightSuspensionStroke: return "1/m²";
    case DesignField::kWeightControlForce: return "1/N²";
    // and squared body accelerations ((m/s²)², (rad/s²)²).
    case DesignField::kWeightHeaveAcceleration: return "s⁴/m²";
    case DesignField::kWeightPitchAcceleration: return "s⁴/rad²";
  }
  return "?";
}

NumberRule RangeOf(DesignField field) {
  const auto open_above_zero = [](double upper) { return NumberRule{0.0, upper, true, false}; };
  switch (field) {
    case DesignField::kSprungMass: return NumberRule::Closed(1.0, 1e6);
    case DesignField::kPitchInertia: return NumberRule::Closed(1e-2, 1e8);
    case DesignField::kCgDistance: return open_above_zero(50.0);
    case DesignField::kUnsprungMass: return NumberRule::Closed(1e-2, 1e5);
    case DesignField::kTyreStiffness: return NumberRule::Closed(1e2, 1e9);
    case DesignField::kDamping: return NumberRule::Closed(0.0, 1e7);
    case DesignField::kStiffness: return open_above_zero(1e9);
    case DesignField::kAlpha: return NumberRule::Closed(0.0, 1.0);
    case DesignField::kBoucWenA: return open_above_zero(1e3);
    // beta and gamma scale |z|^n, so their size goes with n (1e40 m^-20 is a 1 cm bound at
    // n = 20); the limit only keeps beta + gamma and the closure's moments finite.
    case DesignField::kBoucWenBeta: return NumberRule::Closed(-1e100, 1e100);
    case DesignField::kBoucWenGamma: return NumberRule::Closed(-1e100, 1e100);
    case DesignField::kBoucWenN: return NumberRule::Closed(1.0, kMaxBoucWenExponent);
    case DesignField::kRoughness: return open_above_zero(0.1);
    case DesignField::kSpeed: return open_above_zero(150.0);
    case DesignField::kPreviewDistance: return NumberRule::Closed(0.0, 500.0);
    case DesignField::kWeightTyreDeflection: return NumberRule::Closed(0.0, 1e10);
    case DesignField::kWeightSuspensionStroke: return NumberRule::Closed(0.0, 1e10);
    case DesignField::kWeightControlForce: return NumberRule::Closed(1e-16, 1e6);
    case DesignField::kWeightHeaveAcceleration: return NumberRule::Closed(0.0, 1e10);
    case DesignField::kWeightPitchAcceleration: return NumberRule::Closed(0.0, 1e10);
  }
  return NumberRule::Any();
}

}  // namespace halfcar
