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

inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(Dual a, const Dual& b) { return a /= b; }
inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual sqrt(const Dual& a) {
  const double s = std::sqrt(a.v);
  return {s, a.d / (2 * s)};
}

}  // namespace halfcar
