#pragma once
// JSON Pointers into an evaluate spec that name continuous design fields
// (/vehicle/front/damping, /road/speed, /control/weights/rear/control_force, ...), and back:
// the directions `evaluate --gradient` and a study's exact gradients differentiate along; the
// fields that take one of a few strings (the road's ISO 8608 class, the control law), which a
// sweep can vary too; and every pointer a study may vary, for its messages.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "model/design_parameter.h"
#include "spec/design_spec.h"

namespace halfcar {

// The field `pointer` names, or nothing if it names no continuous numeric field.
std::optional<DesignParameter> DesignParameterAt(const std::string& pointer);
// The pointer of a field ("/vehicle/rear/bouc_wen/gamma").
std::string PointerOf(DesignParameter parameter);

// Every field a gradient of `design` can take: all continuous fields, without the LQR
// weights for a passive design (which has none).
std::vector<DesignParameter> DifferentiableParameters(const Design& design);

// The InputError "<what>: \"<pointer>\" is not allowed (expected ...)" of a gradient pointer
// that names no field a gradient can take: the message names the option (`what`) first,
// gradient_pointer() is the pointer asked for.
class GradientPointerError : public InputError {
 public:
  GradientPointerError(const std::string& message, std::string pointer)
      : InputError(message), pointer_(std::move(pointer)) {}
  const std::string& gradient_pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

// The parameters of a list of pointers ("all" expands to DifferentiableParameters), in the
// order given, duplicates removed. Throws GradientPointerError for a pointer that names no
// field of `design` a gradient can take.
std::vector<DesignParameter> ResolveGradientPointers(const std::vector<std::string>& pointers,
                                                     const Design& design,
                                                     const std::string& what);

// A design field that takes one of a list of strings. A study carries its value as the index
// of the string in `choices` (so that a design is still a vector of doubles: its store key,
// task and MPI message stay binary).
enum class DesignChoice { kRoadClass, kControlLaw };
struct DesignChoiceField {
  DesignChoice choice;
  std::string pointer;               // "/road/iso8608_class", "/control/law"
  std::vector<std::string> choices;  // what the design reader allows, in its order
};
const std::vector<DesignChoiceField>& DesignChoiceFields();
// The choice field `pointer` names, or nothing.
const DesignChoiceField* DesignChoiceAt(const std::string& pointer);
// The index of `text` among the field's choices, or nothing.
std::optional<int> ChoiceIndex(const DesignChoiceField& field, const std::string& text);

// A copy of `design` with `values` at `pointers` (same length): a number where the pointer
// names a number, the choice a value indexes where it names a DesignChoiceField (an ISO 8608
// class replaces the road's roughness, as the reader takes one or the other). Throws
// std::invalid_argument for an index that names no choice.
nlohmann::json ApplyDesignValues(const nlohmann::json& design,
                                 const std::vector<std::string>& pointers,
                                 const std::vector<double>& values);
// A value at `pointer` as JSON (the choice's string, else the number) and as text (the
// choice's string, else the shortest round-trip number).
nlohmann::json DesignValueJson(const std::string& pointer, double value);
std::string DesignValueText(const std::string& pointer, double value);

// Every pointer a study may vary in `design`: the continuous fields, the choice fields, each
// axle's rattle_space, the daily exposure and every other number the design document holds
// (a body point's x, the linearization's settings). For "did you mean" and the list of what
// exists.
std::vector<std::string> DesignVariablePointers(const nlohmann::json& design);

// The design's optional objects whose every field has a default (/control/weights/body,
// /health): a study variable may name a field of one the design leaves out.
const std::vector<std::string>& OptionalDesignObjects();

}  // namespace halfcar
