#include "linearization/gaussian_bouc_wen.h"

#include <algorithm>
#include <cmath>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>

namespace halfcar {

namespace {

// Boost promotes double arguments to long double by default, for the last ulp: one
// linearization at non-integer n would cost 4.7 us (the incomplete beta function 1.8 us of it,
// twice per map evaluation); in double the same functions take a tenth of it, within a few ulp.
using DoublePrecision =
    boost::math::policies::policy<boost::math::policies::promote_double<false>>;

double Tgamma(double x) { return boost::math::tgamma(x, DoublePrecision()); }
double Digamma(double x) { return boost::math::digamma(x, DoublePrecision()); }

}  // namespace

double BoucWenSineIntegral(double n, double rho) {
  rho = std::clamp(rho, -1.0, 1.0);
  if (rho == 0.0) return 0.0;
  const double a = 0.5 * (n + 1.0);
  // integral_l^{pi/2} sin^n = (1/2) B(a, 1/2) [1 - I_{sin^2 l}(a, 1/2)], sin^2 l = 1 - rho^2,
  // and 1 - I_{1-x}(a, b) = I_x(b, a). The integral is odd in rho (l -> pi - l).
  const double value = boost::math::beta(a, 0.5, DoublePrecision()) *
                       boost::math::ibeta(0.5, a, rho * rho, DoublePrecision());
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
  const double gamma_a = Tgamma(0.5 * (n + 2.0)) * two_n2 / M_PI;
  const double gamma_b = Tgamma(0.5 * (n + 1.0)) * two_n2 / std::sqrt(M_PI);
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

LinearizationJacobian LinearizeBoucWenJacobian(const BoucWenParameters& p,
                                               const GaussianStrokeStatistics& s) {
  const double n = p.n;
  const double sv = s.velocity_std;
  const double sz = s.z_std;
  const double rho = std::clamp(s.correlation, -1.0, 1.0);
  const double ln2 = std::log(2.0);
  const double two_n2 = std::pow(2.0, 0.5 * n);
  const double gamma_a = Tgamma(0.5 * (n + 2.0)) * two_n2 / M_PI;
  const double gamma_b = Tgamma(0.5 * (n + 1.0)) * two_n2 / std::sqrt(M_PI);
  // d ln(gamma_a) / dn and d ln(gamma_b) / dn.
  const double dlog_a = 0.5 * Digamma(0.5 * (n + 2.0)) + 0.5 * ln2;
  const double dlog_b = 0.5 * Digamma(0.5 * (n + 1.0)) + 0.5 * ln2;
  const double Fs = BoucWenSineIntegral(n, rho);
  const double one_minus = std::max(1.0 - rho * rho, 0.0);
  const double dFs_drho = 2.0 * std::pow(one_minus, 0.5 * (n - 1.0));
  // dF_s/dn = 2 integral_l^{pi/2} sin^n(t) ln(sin t) dt, l = acos(rho).
  double dFs_dn = 0.0;
  if (std::abs(rho) > 0.0) {
    const double l = std::acos(rho);
    auto f = [n](double t) {
      const double st = std::sin(t);
      return st > 0.0 ? std::pow(st, n) * std::log(st) : 0.0;
    };
    // The integrand is analytic on [l, pi/2] (it only flattens to theta ln theta as l -> 0):
    // a fixed 30-point Gauss rule is exact to round-off without adaptive refinement.
    dFs_dn = 2.0 * boost::math::quadrature::gauss<double, 30>::integrate(f, l, 0.5 * M_PI);
  }
  const double sz_n = std::pow(sz, n), sz_n1 = std::pow(sz, n - 1.0);
  // (n - 1) sz^(n - 2), zero for n = 1 whatever sz.
  const double dsz_n1 = n == 1.0 ? 0.0 : (n - 1.0) * std::pow(sz, n - 2.0);
  const double ln_sz = sz > 0.0 ? std::log(sz) : 0.0;  // only multiplies terms that vanish at 0
  const double H = (2.0 / n) * std::pow(one_minus, 0.5 * (n + 1.0)) + rho * Fs;

  const double g1 = sz_n * gamma_a * Fs;
  const double g2 = sz_n * gamma_b;
  const double g3 = n * sv * sz_n1 * gamma_a * H;
  const double g4 = n * rho * sv * sz_n1 * gamma_b;

  // d g / d(sigma_v, sigma_z, rho).
  const double g1_sz = n * sz_n1 * gamma_a * Fs, g1_rho = sz_n * gamma_a * dFs_drho;
  const double g2_sz = n * sz_n1 * gamma_b;
  const double g3_sv = n * sz_n1 * gamma_a * H, g3_sz = n * sv * dsz_n1 * gamma_a * H;
  const double dH_drho = -(n + 1.0) / n * 2.0 * rho * std::pow(one_minus, 0.5 * (n - 1.0)) + Fs +
                         rho * dFs_drho;
  const double g3_rho = n * sv * sz_n1 * gamma_a * dH_drho;
  const double g4_sv = n * rho * sz_n1 * gamma_b, g4_sz = n * rho * sv * dsz_n1 * gamma_b;
  const double g4_rho = n * sv * sz_n1 * gamma_b;
  // d g / dn.
  const double dH_dn = -(2.0 / (n * n)) * std::pow(one_minus, 0.5 * (n + 1.0)) +
                       (one_minus > 0.0 ? (1.0 / n) * std::pow(one_minus, 0.5 * (n + 1.0)) *
                                              std::log(one_minus)
                                        : 0.0) +
                       rho * dFs_dn;
  const double g1_n = g1 * (ln_sz + dlog_a) + sz_n * gamma_a * dFs_dn;
  const double g2_n = g2 * (ln_sz + dlog_b);
  const double g3_n = g3 * (1.0 / n + ln_sz + dlog_a) + n * sv * sz_n1 * gamma_a * dH_dn;
  const double g4_n = g4 * (1.0 / n + ln_sz + dlog_b);

  LinearizationJacobian J;
  // C = A - gamma g1 - beta g2;  K = -gamma g3 - beta g4.
  J.statistics << 0.0, -p.gamma * g1_sz - p.beta * g2_sz, -p.gamma * g1_rho,
      -p.gamma * g3_sv - p.beta * g4_sv, -p.gamma * g3_sz - p.beta * g4_sz,
      -p.gamma * g3_rho - p.beta * g4_rho;
  J.law << 1.0, -g2, -g1, -p.gamma * g1_n - p.beta * g2_n,  //
      0.0, -g4, -g3, -p.gamma * g3_n - p.beta * g4_n;
  return J;
}

}  // namespace halfcar
