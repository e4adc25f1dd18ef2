#include "model/bouc_wen.h"

#include <cmath>
#include <limits>

namespace halfcar {

double BoucWenUltimateDisplacement(const BoucWenParameters& p) {
  const double s = p.beta + p.gamma;
  if (!(s > 0.0)) return std::numeric_limits<double>::infinity();
  return std::pow(p.A / s, 1.0 / p.n);
}

}  // namespace halfcar
