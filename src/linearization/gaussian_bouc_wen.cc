#include "linearization/gaussian_bouc_wen.h"

#include <algorithm>
#include <cmath>

#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/gamma.hpp>

namespace halfcar {

double BoucWenSineIntegral(double n, double rho) {
  rho = std::clamp(rho, -1.0, 1.0);
  if (rho == 0.0) return 0.0;
  const double a = 0.5 * (n + 1.0);
  // integral_l^{pi/2} sin^n = (1/2) B(a, 1/2) [1 - I_{sin^2 l}(a, 1/2)], sin^2 l = 1 - rho^2,
  // and 1 - I_{1-x}(a, b) = I_x(b, a). The integral is odd in rho (l -> pi - l).
  const double value = boost::math::beta(a, 0.5) * boost::math::ibeta(0.5, a, rho * rho);
  return rho > 0 ? value : -value;
}

LinearizedHysteresis LinearizeBoucWen(const BoucWenParameters& p,
                                      const GaussianStrokeStatistics& s) {
  const double n = p.n;
  const double sv = s.velocity_std;
  const double sz = s.z_std;
  const double rho = std::clamp(s.correlation, -1.0, 1.0);
  LinearizedHysteresis out;
  if (n == 1.0) {
    // E[sgn(v) z] = sqrt(2/pi) rho sz, E|z| = sqrt(2/pi) sz, E|v| = sqrt(2/pi) sv,
    // E[sgn(z) v] = sqrt(2/pi) rho sv.
    const double c = std::sqrt(2.0 / M_PI);
    out.C = p.A - c * (p.gamma * rho * sz + p.beta * sz);
    out.K = -c * (p.gamma * sv + p.beta * rho * sv);
    return out;
  }
  const double two_n2 = std::pow(2.0, 0.5 * n);
  const double gamma_a = boost::math::tgamma(0.5 * (n + 2.0)) * two_n2 / M_PI;
  const double gamma_b = boost::math::tgamma(0.5 * (n + 1.0)) * two_n2 / std::sqrt(M_PI);
  const double Fs = BoucWenSineIntegral(n, rho);
  const double sz_n = std::pow(sz, n);
  const double sz_n1 = std::pow(sz, n - 1.0);
  const double g1 = sz_n * gamma_a * Fs;
  const double g2 = sz_n * gamma_b;
  const double g3 = n * sv * sz_n1 * gamma_a *
                    ((2.0 / n) * std::pow(1.0 - rho * rho, 0.5 * (n + 1.0)) + rho * Fs);
  const double g4 = n * rho * sv * sz_n1 * gamma_b;
  out.C = p.A - p.gamma * g1 - p.beta * g2;
  out.K = -p.gamma * g3 - p.beta * g4;
  return out;
}

}  // namespace halfcar
