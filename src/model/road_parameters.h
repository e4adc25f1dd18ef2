#pragma once
// Random road seen by the vehicle: displacement PSD Phi(omega) = c V / omega^2 (two-sided, in
// temporal angular frequency), i.e. white road velocity with two-sided PSD c V.

namespace halfcar {

struct RoadParameters {
  double roughness = 1e-5;  // [m] c in the displacement PSD Phi(omega) = c V / omega^2
  double speed = 20;        // [m/s] forward speed V
};

}  // namespace halfcar
