#include "model/control_parameters.h"

namespace halfcar {

std::string ToString(ControlLaw law) {
  return law == ControlLaw::kPassive ? "passive" : "preview_lqr";
}

}  // namespace halfcar
