#pragma once
// JSON Pointers into an evaluate spec that name continuous design fields
// (/vehicle/front/damping, /road/speed, /control/weights/rear/control_force, ...), and back:
// the directions `evaluate --gradient` and a study's exact gradients differentiate along.
#include <optional>
#include <string>
#include <utility>
#include <vector>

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

}  // namespace halfcar
