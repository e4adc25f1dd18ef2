#include "response/iso2631_weighting.h"

#include <cmath>

namespace halfcar {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
const double kButterworthQ = 1.0 / std::sqrt(2.0);

constexpr Iso2631WeightingParameters kWk{0.4, 100.0, 12.5, 12.5, 0.63, true, 2.37, 0.91, 3.35, 0.91};
constexpr Iso2631WeightingParameters kWe{0.4, 100.0, 1.0, 1.0, 0.63, false, 0, 0, 0, 0};

}  // namespace

const Iso2631WeightingParameters& ParametersOf(Iso2631Weighting weighting) {
  return weighting == Iso2631Weighting::kWk ? kWk : kWe;
}

std::string ToString(Iso2631Weighting weighting) {
  return weighting == Iso2631Weighting::kWk ? "Wk" : "We";
}

std::complex<double> Iso2631Response(Iso2631Weighting weighting, double frequency) {
  const Iso2631WeightingParameters& q = ParametersOf(weighting);
  const std::complex<double> p(0.0, kTwoPi * frequency);
  const double w1 = kTwoPi * q.f1, w2 = kTwoPi * q.f2, w3 = kTwoPi * q.f3, w4 = kTwoPi * q.f4;
  const double sqrt2 = std::sqrt(2.0);
  const std::complex<double> hh = 1.0 / (1.0 + sqrt2 * w1 / p + (w1 / p) * (w1 / p));
  const std::complex<double> hl = 1.0 / (1.0 + sqrt2 * p / w2 + (p / w2) * (p / w2));
  const std::complex<double> ht = (1.0 + p / w3) / (1.0 + p / (q.q4 * w4) + (p / w4) * (p / w4));
  std::complex<double> w = hh * hl * ht;
  if (q.upward_step) {
    const double w5 = kTwoPi * q.f5, w6 = kTwoPi * q.f6;
    w *= (w5 * w5) / (w6 * w6) * (1.0 + p / (q.q5 * w5) + (p / w5) * (p / w5)) /
         (1.0 + p / (q.q6 * w6) + (p / w6) * (p / w6));
  }
  return w;
}

LinearFilter Iso2631Filter(Iso2631Weighting weighting) {
  const Iso2631WeightingParameters& q = ParametersOf(weighting);
  const double w1 = kTwoPi * q.f1, w2 = kTwoPi * q.f2, w3 = kTwoPi * q.f3, w4 = kTwoPi * q.f4;
  // Hh = s^2 / (s^2 + w1/Q s + w1^2), Hl = w2^2 / (s^2 + w2/Q s + w2^2),
  // Ht = (w4^2/w3) (s + w3) / (s^2 + w4/Q4 s + w4^2).
  LinearFilter f = Series(SecondOrderSection(1.0, 0.0, 0.0, w1 / kButterworthQ, w1 * w1),
                          SecondOrderSection(0.0, 0.0, w2 * w2, w2 / kButterworthQ, w2 * w2));
  f = Series(f, SecondOrderSection(0.0, w4 * w4 / w3, w4 * w4, w4 / q.q4, w4 * w4));
  if (q.upward_step) {
    // Hs = (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2): (f5/f6)^2 = 0.50 below f5, 1 above
    // f6 (the standard's table fixes this normalization: 0.967 at 4 Hz).
    const double w5 = kTwoPi * q.f5, w6 = kTwoPi * q.f6;
    f = Series(f, SecondOrderSection(1.0, w5 / q.q5, w5 * w5, w6 / q.q6, w6 * w6));
  }
  return f;
}

std::string ComfortReaction(double a) {
  if (a < 0.315) return "not uncomfortable";
  if (a < 0.5) return "a little uncomfortable";
  if (a < 0.8) return "fairly uncomfortable";
  if (a < 1.25) return "uncomfortable";
  if (a <= 2.0) return "very uncomfortable";
  return "extremely uncomfortable";
}

}  // namespace halfcar
