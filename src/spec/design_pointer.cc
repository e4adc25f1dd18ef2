#include "spec/design_pointer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/errors.h"
#include "base/number_text.h"
#include "spec/json_pointer.h"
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
    {DesignField::kWeightHeaveAcceleration, "/control/weights/body/heave_acceleration"},
    {DesignField::kWeightPitchAcceleration, "/control/weights/body/pitch_acceleration"},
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
         f == DesignField::kWeightControlForce || f == DesignField::kWeightHeaveAcceleration ||
         f == DesignField::kWeightPitchAcceleration;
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

const std::vector<DesignChoiceField>& DesignChoiceFields() {
  static const std::vector<DesignChoiceField> fields = {
      {DesignChoice::kRoadClass, "/road/iso8608_class", {"A", "B", "C", "D", "E", "F", "G", "H"}},
      {DesignChoice::kControlLaw, "/control/law", {"passive", "preview_lqr"}},
  };
  return fields;
}

const DesignChoiceField* DesignChoiceAt(const std::string& pointer) {
  for (const DesignChoiceField& f : DesignChoiceFields()) {
    if (f.pointer == pointer) return &f;
  }
  return nullptr;
}

std::optional<int> ChoiceIndex(const DesignChoiceField& field, const std::string& text) {
  const auto it = std::find(field.choices.begin(), field.choices.end(), text);
  if (it == field.choices.end()) return std::nullopt;
  return static_cast<int>(it - field.choices.begin());
}

namespace {

const std::string& ChoiceText(const DesignChoiceField& field, double value) {
  if (!(value >= 0) || value >= static_cast<double>(field.choices.size()) ||
      value != std::floor(value)) {
    throw std::invalid_argument(field.pointer + ": " + FormatNumber(value) +
                                " is no index of a choice");
  }
  return field.choices[static_cast<size_t>(value)];
}

}  // namespace

nlohmann::json ApplyDesignValues(const nlohmann::json& design,
                                 const std::vector<std::string>& pointers,
                                 const std::vector<double>& values) {
  if (pointers.size() != values.size()) {
    throw std::invalid_argument("ApplyDesignValues: pointers and values differ in length");
  }
  nlohmann::json out = design;
  for (size_t i = 0; i < pointers.size(); ++i) {
    const DesignChoiceField* choice = DesignChoiceAt(pointers[i]);
    if (!choice) {
      out[nlohmann::json::json_pointer(pointers[i])] = values[i];
      continue;
    }
    out[nlohmann::json::json_pointer(pointers[i])] = ChoiceText(*choice, values[i]);
    if (choice->choice == DesignChoice::kRoadClass && out["road"].is_object()) {
      out["road"].erase("roughness");
    }
  }
  return out;
}

nlohmann::json DesignValueJson(const std::string& pointer, double value) {
  if (const DesignChoiceField* choice = DesignChoiceAt(pointer)) return ChoiceText(*choice, value);
  return value;
}

std::string DesignValueText(const std::string& pointer, double value) {
  if (const DesignChoiceField* choice = DesignChoiceAt(pointer)) return ChoiceText(*choice, value);
  return FormatNumber(value);
}

std::vector<std::string> DesignVariablePointers(const nlohmann::json& design) {
  std::vector<std::string> out;
  const auto add = [&out](const std::string& p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  for (const DesignParameter& p : AllDesignParameters()) add(PointerOf(p));
  for (const DesignChoiceField& f : DesignChoiceFields()) add(f.pointer);
  add("/vehicle/front/rattle_space");
  add("/vehicle/rear/rattle_space");
  add("/health/exposure_hours");
  for (const std::string& p : NumericLeaves(design)) add(p);
  return out;
}

const std::vector<std::string>& OptionalDesignObjects() {
  static const std::vector<std::string> objects = {"/control/weights/body", "/health"};
  return objects;
}

}  // namespace halfcar
