#pragma once
// ISO 8608:2016 road classes. A class is given by its displacement PSD at the reference
// spatial frequency n0 = 0.1 cycles/m, Gd(n) = Gd(n0) (n / n0)^-w with w = 2 (one-sided, in
// spatial frequency n [cycles/m]); classes A to H take the geometric means 16e-6 * 4^k m^3.
// In the spec's form Phi(omega) = c V / omega^2 (two-sided, temporal angular frequency):
// omega = 2 pi n V, Phi(omega) d omega = Gd(n) dn / 2, so
//   c = pi n0^2 Gd(n0)   (docs/spec.md derives it).
#include <optional>
#include <string>

namespace halfcar {

inline constexpr double kIso8608ReferenceFrequency = 0.1;  // n0 [cycles/m]

// Gd(n0) [m^3] of class "A" ... "H"; nullopt for anything else.
std::optional<double> Iso8608DisplacementPsd(const std::string& road_class);

// c [m] of the class (nullopt for an unknown class).
std::optional<double> Iso8608Roughness(const std::string& road_class);

// The class whose band [Gd/2, 2 Gd) (a factor of 2 either side of the geometric mean, the
// standard's class limits) holds the roughness c; "A" below A's band, "H" above H's.
std::string Iso8608ClassOf(double roughness);

}  // namespace halfcar
