#include "spec/design_pointer.h"

#include <algorithm>

#include "base/errors.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {

struct Entry {
  DesignField field;
  const char* suffix;  // pointer below the axle (or the whole pointer for global fields)
};

constexpr Entry kGlobal[] = {
    {DesignField::kSprungMass, "/vehicle/sprung_mass"},
    {DesignField::kPitchInertia, "/vehicle/pitch_inertia"},
    {DesignField::kRoughness, "/road/roughness"},
    {DesignField::kSpeed, "/road/speed"},
    {DesignField::kPreviewDistance, "/control/preview_distance"},
};

// Per axle: /vehicle/<axle><suffix> or, for the weights, /control/weights/<axle><suffix>.
constexpr Entry kAxle[] = {
    {DesignField::kCgDistance, "/cg_distance"},
    {DesignField::kUnsprungMass, "/unsprung_mass"},
    {DesignField::kTyreStiffness, "/tyre_stiffness"},
    {DesignField::kDamping, "/damping"},
    {DesignField::kStiffness, "/stiffness"},
    {DesignField::kAlpha, "/alpha"},
    {DesignField::kBoucWenA, "/bouc_wen/A"},
    {DesignField::kBoucWenBeta, "/bouc_wen/beta"},
    {DesignField::kBoucWenGamma, "/bouc_wen/gamma"},
    {DesignField::kBoucWenN, "/bouc_wen/n"},
};
constexpr Entry kWeights[] = {
    {DesignField::kWeightTyreDeflection, "/tyre_deflection"},
    {DesignField::kWeightSuspensionStroke, "/suspension_stroke"},
    {DesignField::kWeightControlForce, "/control_force"},
};

const char* AxleName(int axle) { return axle == 0 ? "front" : "rear"; }

bool IsWeight(DesignField f) {
  return f == DesignField::kWeightTyreDeflection || f == DesignField::kWeightSuspensionStroke ||
         f == DesignField::kWeightControlForce;
}

}  // namespace

std::string PointerOf(DesignParameter p) {
  for (const Entry& e : kGlobal) {
    if (e.field == p.field) return e.suffix;
  }
  for (const Entry& e : kAxle) {
    if (e.field == p.field) return std::string("/vehicle/") + AxleName(p.axle) + e.suffix;
  }
  for (const Entry& e : kWeights) {
    if (e.field == p.field) return std::string("/control/weights/") + AxleName(p.axle) + e.suffix;
  }
  return "";
}

std::optional<DesignParameter> DesignParameterAt(const std::string& pointer) {
  for (const DesignParameter& p : AllDesignParameters()) {
    if (PointerOf(p) == pointer) return p;
  }
  return std::nullopt;
}

std::vector<DesignParameter> DifferentiableParameters(const Design& design) {
  std::vector<DesignParameter> out;
  for (const DesignParameter& p : AllDesignParameters()) {
    if (design.control.law == ControlLaw::kPassive && IsWeight(p.field)) continue;
    out.push_back(p);
  }
  return out;
}

std::vector<DesignParameter> ResolveGradientPointers(const std::vector<std::string>& pointers,
                                                     const Design& design,
                                                     const std::string& what) {
  const std::vector<DesignParameter> allowed = DifferentiableParameters(design);
  std::vector<DesignParameter> out;
  auto add = [&](const DesignParameter& p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  for (const std::string& pointer : pointers) {
    if (pointer == "all") {
      for (const DesignParameter& p : allowed) add(p);
      continue;
    }
    const std::optional<DesignParameter> p = DesignParameterAt(pointer);
    if (!p || std::find(allowed.begin(), allowed.end(), *p) == allowed.end()) {
      const bool weight = p && IsWeight(p->field);
      throw GradientPointerError(
          NotAllowed(what, "\"" + pointer + "\"",
                     weight ? "a continuous field of this spec: a passive design has no LQR "
                              "weights"
                            : "\"all\" or a JSON Pointer to a continuous numeric field of the "
                              "spec, e.g. /vehicle/front/damping, /road/speed, "
                              "/control/preview_distance (docs/spec.md)"),
          pointer);
    }
    add(*p);
  }
  return out;
}

}  // namespace halfcar
