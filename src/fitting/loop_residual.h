#pragma once
// Force residual of one measured loop, templated so ceres::Jet differentiates it exactly
// through the integration of z (automatic differentiation, no numeric differences).
//
// z is integrated along the measured displacement taken as piecewise linear in time, so the
// velocity is constant on each sample interval; each interval is covered by classical RK4
// steps (more than one when the law is stiff there, see SubstepCount). The damping force
// uses the central-difference velocity at each sample.
//
// |z|^n is not differentiable at z = 0 for n < 2 and its n-derivative |z|^n ln|z| is 0 * inf
// there in Jet arithmetic, so |z| is replaced by sqrt(z^2 + eps^2) with eps = 1e-9 of the
// loop's largest |x|: a change of the law below 1e-9 relative, and finite derivatives.
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include <ceres/jet.h>

#include "fitting/fit_options.h"
#include "fitting/fit_parameters.h"
#include "fitting/loop_data.h"

namespace halfcar {

inline double ScalarPart(double x) { return x; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& x) { return x.a; }

// Exponents whose power is taken by multiplication: the grid initializer's shapes and the
// usual fixed exponents.
inline bool IsSmallIntegralExponent(double n) {
  return n == 1.0 || n == 2.0 || n == 3.0 || n == 4.0;
}

// a^n for a > 0: by multiplication for n = 1, 2, 3, 4 (exact to rounding, where exp(n ln a)
// carries the error of ln a times n), else exp(n ln a); `log_a` = ln a is used only then (the
// Jet overload below has it anyway). The log and exp were a quarter of a fit.
inline double BoucWenPower(double a, double n, double log_a) {
  if (n == 1.0) return a;
  if (n == 2.0) return a * a;
  if (n == 3.0) return a * a * a;
  if (n == 4.0) {
    const double a2 = a * a;
    return a2 * a2;
  }
  return std::exp(n * log_a);
}
inline double BoucWenPower(double a, double n) {
  return BoucWenPower(a, n, IsSmallIntegralExponent(n) ? 0.0 : std::log(a));
}

// dz/dt of the smoothed Bouc–Wen law (see file comment); eps2 = eps^2.
template <typename T>
T SmoothBoucWenRate(const T& A, const T& beta, const T& gamma, const T& n, const T& z,
                    double v, double eps2) {
  using std::exp;
  using std::log;
  using std::sqrt;
  const T abs_z = sqrt(z * z + eps2);
  T abs_z_n;  // |z|^n; in Jet arithmetic by exp and log, which carry the derivative in n
  if constexpr (std::is_same_v<T, double>) {
    abs_z_n = BoucWenPower(abs_z, n);
  } else {
    abs_z_n = exp(n * log(abs_z));
  }
  const T z_abs_z_n1 = z * abs_z_n / abs_z;  // z |z|^(n-1)
  return A * v - beta * abs_z_n * v - gamma * std::abs(v) * z_abs_z_n1;
}

// The same for Jets, by the chain rule on the scalar parts: the value is computed exactly as
// for T = double above (same operations, same order, so the same bits: a cost evaluation and
// a Jacobian evaluation at one point agree), the derivative as one combination of the five
// inputs' derivative vectors. Jet arithmetic through sqrt, log, exp and two divisions would
// make this 40 % of a fit.
template <int N>
ceres::Jet<double, N> SmoothBoucWenRate(const ceres::Jet<double, N>& A,
                                        const ceres::Jet<double, N>& beta,
                                        const ceres::Jet<double, N>& gamma,
                                        const ceres::Jet<double, N>& n,
                                        const ceres::Jet<double, N>& z, double v, double eps2) {
  const double abs_z = std::sqrt(z.a * z.a + eps2);
  const double log_abs_z = std::log(abs_z);
  const double abs_z_n = BoucWenPower(abs_z, n.a, log_abs_z);  // |z|^n
  const double abs_z_n1 = abs_z_n / abs_z;            // |z|^(n-1)
  const double z_abs_z_n1 = z.a * abs_z_n / abs_z;   // z |z|^(n-1)
  const double abs_v = std::abs(v);
  ceres::Jet<double, N> f;
  f.a = A.a * v - beta.a * abs_z_n * v - gamma.a * abs_v * z_abs_z_n1;
  // d|z|/dz = z/|z|; d|z|^n = |z|^n (ln|z| dn + n z/|z|^2 dz);
  // d(z |z|^(n-1)) = z |z|^(n-1) ln|z| dn + |z|^(n-1) (1 + (n-1) z^2/|z|^2) dz.
  const double z_over_a2 = z.a / (abs_z * abs_z);
  const double df_dn = -beta.a * v * abs_z_n * log_abs_z - gamma.a * abs_v * z_abs_z_n1 * log_abs_z;
  const double df_dz = -beta.a * v * n.a * abs_z_n * z_over_a2 -
                       gamma.a * abs_v * abs_z_n1 * (1.0 + (n.a - 1.0) * z.a * z_over_a2);
  f.v = v * A.v - (abs_z_n * v) * beta.v - (abs_v * z_abs_z_n1) * gamma.v + df_dn * n.v +
        df_dz * z.v;
  return f;
}

class LoopResidual {
 public:
  explicit LoopResidual(const LoopData& loop) : loop_(loop) {
    const size_t m = loop.size();
    interval_velocity_.resize(m > 0 ? m - 1 : 0);
    for (size_t i = 0; i + 1 < m; ++i) {
      interval_velocity_[i] = (loop.displacement[i + 1] - loop.displacement[i]) /
                              (loop.time[i + 1] - loop.time[i]);
    }
    sample_velocity_.resize(m);
    for (size_t i = 0; i < m; ++i) {
      const size_t lo = i == 0 ? 0 : i - 1;
      const size_t hi = i + 1 == m ? i : i + 1;
      sample_velocity_[i] = (loop.displacement[hi] - loop.displacement[lo]) /
                            (loop.time[hi] - loop.time[lo]);
    }
    double x_max = 0.0;
    for (double x : loop.displacement) x_max = std::max(x_max, std::abs(x));
    const double eps = 1e-9 * (x_max > 0.0 ? x_max : 1.0);
    eps2_ = eps * eps;
  }

  int num_residuals() const { return static_cast<int>(loop_.size()); }

  // shared: the fit_parameter::kNumShared parameters; z0: initial z; residual: model minus measured force.
  template <typename T>
  bool operator()(const T* shared, const T* z0, T* residual) const {
    return Evaluate(shared, z0[0], residual);
  }

  template <typename T>
  bool Evaluate(const T* shared, const T& z0, T* residual) const {
    const T& k = shared[fit_parameter::kStiffness];
    const T& alpha = shared[fit_parameter::kAlpha];
    const T& c = shared[fit_parameter::kDamping];
    const T elastic = alpha * k;
    const T hysteretic = (1.0 - alpha) * k;
    T z = z0;
    const size_t m = loop_.size();
    for (size_t i = 0; i < m; ++i) {
      if (i > 0 && !Advance(shared, i - 1, &z)) return false;
      residual[i] = c * sample_velocity_[i] + elastic * loop_.displacement[i] + hysteretic * z +
                    shared[fit_parameter::kForceOffset] - loop_.force[i];
    }
    return true;
  }

  // z at every sample (double), the trajectory the residual uses.
  std::vector<double> Trajectory(const SharedVector& p, double z0) const {
    std::vector<double> z(loop_.size());
    double zi = z0;
    for (size_t i = 0; i < loop_.size(); ++i) {
      if (i > 0) Advance(p.data(), i - 1, &zi);
      z[i] = zi;
    }
    return z;
  }

  const std::vector<double>& sample_velocity() const { return sample_velocity_; }

 private:
  // RK4 steps per interval: the local rate Jacobian |d(dz/dt)/dz| <= (|beta|+|gamma|) n
  // |z|^(n-1) |v| times the interval must stay well inside RK4's stability region (~2.8).
  template <typename T>
  int SubstepCount(const T* p, const T& z, size_t interval, double h) const {
    const double n = ScalarPart(p[fit_parameter::kN]);
    const double saturation = (std::abs(ScalarPart(p[fit_parameter::kBeta])) + std::abs(ScalarPart(p[fit_parameter::kGamma]))) * n;
    const double speed = std::abs(interval_velocity_[interval]);
    const double magnitude = std::abs(ScalarPart(z)) + 1e-30;
    // For n >= 1 and |z| <= 1 the power is at most 1, so this bound of the product below
    // (each rounding is monotone) settles one step without the pow, the same count as with
    // it: most intervals of a loop.
    if (n >= 1.0 && magnitude <= 1.0 && saturation * speed * h / 0.5 <= 1.0) return 1;
    const double rate_jacobian = saturation * std::pow(magnitude, n - 1.0) * speed;
    const double steps = std::ceil(rate_jacobian * h / 0.5);
    return static_cast<int>(std::clamp(steps, 1.0, 64.0));
  }

  // Integrates z over sample interval `interval`; false if z became non-finite.
  template <typename T>
  bool Advance(const T* p, size_t interval, T* z) const {
    const double h_total = loop_.time[interval + 1] - loop_.time[interval];
    const double v = interval_velocity_[interval];
    const int steps = SubstepCount(p, *z, interval, h_total);
    const double h = h_total / steps;
    for (int s = 0; s < steps; ++s) {
      const T k1 = SmoothBoucWenRate(p[fit_parameter::kA], p[fit_parameter::kBeta], p[fit_parameter::kGamma], p[fit_parameter::kN], *z, v, eps2_);
      const T k2 = SmoothBoucWenRate(p[fit_parameter::kA], p[fit_parameter::kBeta], p[fit_parameter::kGamma], p[fit_parameter::kN], T(*z + 0.5 * h * k1), v, eps2_);
      const T k3 = SmoothBoucWenRate(p[fit_parameter::kA], p[fit_parameter::kBeta], p[fit_parameter::kGamma], p[fit_parameter::kN], T(*z + 0.5 * h * k2), v, eps2_);
      const T k4 = SmoothBoucWenRate(p[fit_parameter::kA], p[fit_parameter::kBeta], p[fit_parameter::kGamma], p[fit_parameter::kN], T(*z + h * k3), v, eps2_);
      *z += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return std::isfinite(ScalarPart(*z));
  }

  const LoopData& loop_;
  std::vector<double> interval_velocity_;
  std::vector<double> sample_velocity_;
  double eps2_ = 0.0;
};

// The residual in scaled parameters theta = p / scale, the variables Ceres sees. Scales
// that make the Jacobian's columns comparable (fit in bouc_wen_fit.cc) keep the Gram matrix
// J^T J far from the 1e-16 conditioning limit that the raw units (k ~ 1e4 N/m, z0 ~ 1e-3 m,
// beta ~ 1e4 m^-n) would push it to, so ceres::Covariance can invert it.
//
// A robust loss rho acts per sample: each residual r becomes sign(r) sqrt(rho(r^2)), whose
// sum of squares is the robust cost. (A ceres::LossFunction would act on the squared norm of
// a whole loop, the residual block, and so could not discount single outlying samples.)
class ScaledLoopResidual {
 public:
  ScaledLoopResidual(const LoopData& loop, const SharedVector& scale, double z0_scale,
                     LossKind loss = LossKind::kNone, double loss_scale = 1.0)
      : residual_(loop), scale_(scale), z0_scale_(z0_scale), loss_(loss), a_(loss_scale) {}

  int num_residuals() const { return residual_.num_residuals(); }

  template <typename T>
  bool operator()(const T* theta, const T* theta_z0, T* residual) const {
    T p[fit_parameter::kNumShared];
    for (int j = 0; j < fit_parameter::kNumShared; ++j) p[j] = theta[j] * scale_[j];
    if (!residual_.Evaluate(p, T(theta_z0[0] * z0_scale_), residual)) return false;
    if (loss_ != LossKind::kNone) {
      for (int i = 0; i < num_residuals(); ++i) residual[i] = Robustify(residual[i]);
    }
    return true;
  }

  // sign(r) sqrt(rho(r^2)); equal to r to first order near 0 (taken exactly there so the
  // square root's derivative stays finite).
  template <typename T>
  T Robustify(const T& r) const {
    using std::log;
    using std::sqrt;
    const double magnitude = std::abs(ScalarPart(r));
    if (magnitude < 1e-6 * a_) return r;
    const T r2 = r * r;
    const double a2 = a_ * a_;
    T rho;
    switch (loss_) {
      case LossKind::kHuber:
        if (magnitude <= a_) return r;
        rho = 2.0 * a_ * (ScalarPart(r) > 0 ? r : T(-r)) - a2;
        break;
      case LossKind::kSoftL1: rho = 2.0 * a2 * (sqrt(1.0 + r2 / a2) - 1.0); break;
      case LossKind::kCauchy: rho = a2 * log(1.0 + r2 / a2); break;
      default: return r;
    }
    const T root = sqrt(rho);
    return ScalarPart(r) > 0 ? root : T(-root);
  }

 private:
  LoopResidual residual_;
  SharedVector scale_;
  double z0_scale_;
  LossKind loss_;
  double a_;
};

}  // namespace halfcar
