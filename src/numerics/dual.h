#pragma once
// A forward-mode dual number v + d eps (eps^2 = 0): arithmetic on Dual carries the derivative
// along one direction exactly, to round-off. Used where a small model formula is differentiated
// by running it on Duals (the half car's system matrices), rather than by hand.
#include <cmath>

namespace halfcar {

struct Dual {
  double v = 0;  // value
  double d = 0;  // derivative along the direction

  Dual() = default;
  constexpr Dual(double value, double derivative = 0) : v(value), d(derivative) {}

  Dual& operator+=(const Dual& b) { v += b.v; d += b.d; return *this; }
  Dual& operator-=(const Dual& b) { v -= b.v; d -= b.d; return *this; }
  Dual& operator*=(const Dual& b) { d = d * b.v + v * b.d; v *= b.v; return *this; }
  Dual& operator/=(const Dual& b) { d = (d * b.v - v * b.d) / (b.v * b.v); v /= b.v; return *this; }
};

// The value, for code written once for double and Dual.
inline double ValueOf(double x) { return x; }
inline double ValueOf(const Dual& x) { return x.v; }

inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(Dual a, const Dual& b) { return a /= b; }
inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual sqrt(const Dual& a) {
  const double s = std::sqrt(a.v);
  return {s, a.d / (2 * s)};
}
inline Dual exp(const Dual& a) {
  const double e = std::exp(a.v);
  return {e, e * a.d};
}
// d erfc(x)/dx = -2/sqrt(pi) exp(-x^2).
inline Dual erfc(const Dual& a) {
  return {std::erfc(a.v), -M_2_SQRTPI * std::exp(-a.v * a.v) * a.d};
}
// sqrt(a^2 + b^2) without overflow, as std::hypot; its derivative (a da + b db) / h, 0 at
// the origin (where it has none, as sqrt's).
inline Dual hypot(const Dual& a, const Dual& b) {
  const double h = std::hypot(a.v, b.v);
  return {h, h > 0 ? (a.v * a.d + b.v * b.d) / h : 0.0};
}

}  // namespace halfcar
