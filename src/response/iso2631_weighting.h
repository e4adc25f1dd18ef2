#pragma once
// ISO 2631-1:1997 frequency weightings (Annex A; the filters of ISO 8041): the band limits
// Hh (high pass, f1) and Hl (low pass, f2), both second-order Butterworth, the
// acceleration-velocity transition Ht (f3, f4, Q4) and, for Wk, the upward step Hs (f5, Q5,
// f6, Q6). W = Hh Hl Ht Hs.
//   Wk (vertical, seated/standing/recumbent z): f1 0.4, f2 100, f3 = f4 12.5, Q4 0.63,
//        f5 2.37, Q5 0.91, f6 3.35, Q6 0.91 Hz;
//   We (rotational: pitch, roll, yaw): f1 0.4, f2 100, f3 = f4 1, Q4 0.63, no upward step.
#include <complex>
#include <string>

#include "numerics/linear_filter.h"

namespace halfcar {

enum class Iso2631Weighting { kWk, kWe };

struct Iso2631WeightingParameters {
  double f1, f2, f3, f4, q4;  // [Hz], Q [-]
  bool upward_step;
  double f5, q5, f6, q6;      // [Hz], Q [-] (upward_step only)
};

const Iso2631WeightingParameters& ParametersOf(Iso2631Weighting weighting);
std::string ToString(Iso2631Weighting weighting);  // "Wk", "We"

// W(i 2 pi f) from the standard's transfer functions, evaluated directly.
std::complex<double> Iso2631Response(Iso2631Weighting weighting, double frequency);

// The same weighting as a state-space filter (8 states for Wk, 6 for We), unit input: the
// acceleration in m/s^2 (or rad/s^2), output the weighted acceleration.
LinearFilter Iso2631Filter(Iso2631Weighting weighting);

// ISO 2631-1 Annex C comfort reactions by the total value a_v [m/s^2]. The standard's bands
// overlap (0.315-0.63, 0.5-1, 0.8-1.6, 1.25-2.5); each band here starts where the standard's
// starts: < 0.315 "not uncomfortable", < 0.5 "a little uncomfortable", < 0.8 "fairly
// uncomfortable", < 1.25 "uncomfortable", <= 2 "very uncomfortable", above 2 "extremely
// uncomfortable".
std::string ComfortReaction(double total_value);

// The seat-surface rotational multiplying factor for pitch in the total value [m/rad].
inline constexpr double kIso2631PitchFactor = 0.40;

}  // namespace halfcar
