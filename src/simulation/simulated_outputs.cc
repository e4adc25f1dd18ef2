#include "simulation/simulated_outputs.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "numerics/dual.h"

namespace halfcar {

namespace {

// The pooled statistics in the shape the output table reads, each value taken by `pick`
// from (value, standard error, lower, upper); the design's own numbers exact.
template <typename T, typename Pick>
ResponseStatistics<T> Statistics(const Design& design, const MonteCarloResult& r, Pick pick) {
  const RmsStatistics& rms = r.statistics;
  const RideStatistics& ride = r.ride;
  const RideColumns& c = ride.columns;
  const auto at_rms = [&](int i) {
    return pick(rms.rms(i), rms.standard_error(i), rms.lower(i), rms.upper(i));
  };
  const auto at_ride = [&](int i) {
    return pick(ride.value(i), ride.standard_error(i), ride.lower(i), ride.upper(i));
  };
  ResponseStatistics<T> s;
  for (int i = 0; i < output::kCount; ++i) s.rms[static_cast<size_t>(i)] = at_rms(i);
  s.heave_weighted_rms = at_ride(RideColumns::kHeaveWeighted);
  s.pitch_weighted_rms = at_ride(RideColumns::kPitchWeighted);
  s.places.push_back({at_rms(output::kHeaveAcceleration), at_ride(RideColumns::kHeaveWeighted),
                      at_ride(RideColumns::kCgTotal), at_ride(c.WeightedFourthPower(0))});
  for (int i = 0; i < c.points; ++i) {
    s.places.push_back({at_ride(c.PointVertical(i)), at_ride(c.PointWeighted(i)),
                        at_ride(c.PointTotal(i)), at_ride(c.WeightedFourthPower(i + 1))});
  }
  for (int a = 0; a < 2; ++a) {
    const size_t k = static_cast<size_t>(a);
    s.lift_off_probability[k] = at_ride(c.LiftOff(a));
    s.exceedance_probability[k] = at_ride(c.BeyondRattleSpace(a));
    s.bump_stop_hits_per_km[k] = at_ride(c.BumpStopHitsPerKm(a));
    s.static_load[k] = T(a == 0 ? FrontStaticLoad(design.vehicle) : RearStaticLoad(design.vehicle));
    s.tyre_stiffness[k] = T((a == 0 ? design.vehicle.front : design.vehicle.rear).tyre_stiffness);
  }
  return s;
}

}  // namespace

SimulatedOutputs SimulatedOutputValues(const Design& design, const MonteCarloResult& result) {
  SimulatedOutputs out;
  out.layout = LayoutOf(ShapeOf(design));
  const size_t n = static_cast<size_t>(out.layout->value_count());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  out.value.assign(n, kNaN);
  out.standard_error.assign(n, kNaN);
  out.lower.assign(n, kNaN);
  out.upper.assign(n, kNaN);
  const OutputLayout& layout = *out.layout;
  FillResponseOutputs(layout, design,
                      Statistics<double>(design, result, [](double v, double, double, double) { return v; }),
                      kSimulate, out.value);
  // The delta method: the formula on a Dual carrying the statistic's standard error.
  std::vector<Dual> tangent(n);
  FillResponseOutputs(layout, design,
                      Statistics<Dual>(design, result, [](double v, double se, double, double) { return Dual(v, se); }),
                      kSimulate, tangent);
  std::vector<double> lower(n, kNaN), upper(n, kNaN);
  FillResponseOutputs(layout, design,
                      Statistics<double>(design, result, [](double, double, double lo, double) { return lo; }),
                      kSimulate, lower);
  FillResponseOutputs(layout, design,
                      Statistics<double>(design, result, [](double, double, double, double hi) { return hi; }),
                      kSimulate, upper);
  for (const OutputLayout::Entry& e : layout.entries()) {
    if (!SimulatedOutputs::Simulated(e)) continue;
    const size_t i = static_cast<size_t>(e.offset);
    out.standard_error[i] = std::abs(tangent[i].d);
    out.lower[i] = std::min(lower[i], upper[i]);
    out.upper[i] = std::max(lower[i], upper[i]);
  }
  return out;
}

}  // namespace halfcar
