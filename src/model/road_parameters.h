#pragma once
// Random road seen by the vehicle: displacement PSD Phi(omega) = c V / omega^2 (two-sided, in
// temporal angular frequency), i.e. white road velocity with two-sided PSD c V.

#include <string>

namespace halfcar {

struct RoadParameters {
  double roughness = 1e-5;  // [m] c in the displacement PSD Phi(omega) = c V / omega^2
  double speed = 20;        // [m/s] forward speed V
  // The ISO 8608 class the roughness was taken from ("A" to "H"), empty when the spec gave c.
  std::string iso8608_class;
};

}  // namespace halfcar
