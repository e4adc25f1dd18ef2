#include "simulation/monte_carlo_spec.h"

#include <cmath>
#include <sstream>

namespace halfcar {

std::string ToString(Actuator actuator) {
  return actuator == Actuator::kActive ? "active" : "semi_active_clipped";
}

int MonteCarloOptions::steps() const {
  return static_cast<int>(std::llround(duration / time_step));
}

int MonteCarloOptions::transient_steps() const {
  return static_cast<int>(std::ceil(transient / time_step - 1e-9));
}

MonteCarloOptions ReadMonteCarloOptions(io::ObjectReader& block) {
  using io::NumberRule;
  MonteCarloOptions o;
  o.realizations = block.IntegerOr("realizations", o.realizations, NumberRule::Count(2, 1e7));
  o.duration = block.NumberOr("duration", o.duration, {0.0, 1e6, true, false});
  o.time_step = block.NumberOr("time_step", o.time_step, {0.0, 0.1, true, false});
  o.transient = block.NumberOr("transient", o.transient, NumberRule::NonNegative());
  o.seed = static_cast<std::uint64_t>(
      block.NumberOr("seed", static_cast<double>(o.seed), NumberRule::Count(0, 9007199254740992.0)));
  o.road.frequencies =
      block.IntegerOr("frequencies", o.road.frequencies, NumberRule::Count(1, 1e6));
  o.road.cutoff_frequency =
      block.NumberOr("cutoff_frequency", o.road.cutoff_frequency, NumberRule::Positive());
  o.road.jitter = block.NumberOr("jitter", o.road.jitter, {0.0, 1.0, false, true});
  o.actuator = block.ChoiceOr("actuator", "active", {"active", "semi_active_clipped"}) == "active"
                   ? Actuator::kActive
                   : Actuator::kSemiActiveClipped;
  o.threads = block.IntegerOr("threads", o.threads, NumberRule::Count(0, 1024));
  block.Finish();

  // Couplings are reported at the key the spec gave (the other one may be a default).
  auto fail = [&](const char* key, double value, const std::string& expected) {
    const nlohmann::json* raw = block.Find(key);
    io::Fail(block.PathOf(key), raw ? *raw : nlohmann::json(value), expected);
  };
  std::ostringstream s;
  s.precision(12);
  const double ratio = o.duration / o.time_step;
  if (std::abs(ratio - std::round(ratio)) > 1e-6 * std::max(1.0, ratio) || ratio > 2e9) {
    s << "a step dividing duration = " << o.duration << " s into at most 2e9 whole steps";
    fail("time_step", o.time_step, s.str());
  }
  if (!(o.transient < o.duration - o.time_step * 0.5)) {
    if (block.Has("transient")) {
      s << "a number < duration = " << o.duration << " s (at least one step must be kept)";
      fail("transient", o.transient, s.str());
    }
    s << "a number > transient = " << o.transient << " s (at least one step must be kept)";
    fail("duration", o.duration, s.str());
  }
  // The half-step grid carries the road: the time step's Nyquist frequency must exceed f_c.
  if (!(o.road.cutoff_frequency < 0.5 / o.time_step)) {
    if (block.Has("cutoff_frequency")) {
      s << "a cut-off [Hz] below the Nyquist frequency 1 / (2 time_step) = " << 0.5 / o.time_step
        << " Hz";
      fail("cutoff_frequency", o.road.cutoff_frequency, s.str());
    }
    s << "a step < 1 / (2 cutoff_frequency) = " << 0.5 / o.road.cutoff_frequency
      << " s (the road cut-off must lie below the Nyquist frequency)";
    fail("time_step", o.time_step, s.str());
  }
  return o;
}

MonteCarloOptions ReadMonteCarloBlock(io::ObjectReader& root) {
  const nlohmann::json* block = root.Find("monte_carlo");
  if (block == nullptr) return {};
  io::ObjectReader reader(*block, root.PathOf("monte_carlo"));
  return ReadMonteCarloOptions(reader);
}

}  // namespace halfcar
