#include "simulation/monte_carlo_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/number_rule.h"
#include "base/number_text.h"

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

std::string MonteCarloOptions::HistoryLimitProblem() const {
  if (steps() <= kMaxHistorySteps) return "";
  std::ostringstream s;
  s << "a realization of " << steps() << " steps is too long to keep its time histories (at most "
    << kMaxHistorySteps << " steps, about 1 kB each in memory); shorten monte_carlo.duration "
    << "or leave the histories out";
  return s.str();
}

bool MonteCarloOptions::IsValid(std::string* why,
                                const std::function<bool(std::string_view)>& given) const {
  if (!CheckSetting("realizations", realizations, NumberRule::Count(2, 1e6), why) ||
      !CheckSetting("duration", duration, {0.0, 1e6, true, false}, why) ||
      !CheckSetting("time_step", time_step, {0.0, 0.1, true, false}, why) ||
      !CheckSetting("transient", transient, NumberRule::NonNegative(), why) ||
      !CheckSetting("seed", static_cast<double>(seed), NumberRule::Count(0, 9007199254740992.0),
                    why) ||
      !CheckSetting("frequencies", road.frequencies, NumberRule::Count(1, 1e6), why) ||
      !CheckSetting("cutoff_frequency", road.cutoff_frequency, NumberRule::Positive(), why) ||
      !CheckSetting("jitter", road.jitter, {0.0, 1.0, false, true}, why) ||
      !CheckSetting("threads", threads, NumberRule::Count(0, 1024), why)) {
    return false;
  }
  auto set = [&](std::string_view key) { return given ? given(key) : false; };
  auto fail = [&](const char* key, double value, const std::string& expected) {
    return Invalid(why, NotAllowed(key, FormatNumber(value), expected));
  };
  std::ostringstream s;
  s.precision(12);
  const double ratio = duration / time_step;
  // A realization keeps its road inputs for the whole run (about 64 B per step and thread), so
  // the step count is what bounds the memory: 2e7 steps are about 1.3 GB per thread.
  if (std::abs(ratio - std::round(ratio)) > 1e-6 * std::max(1.0, ratio) || ratio > kMaxSteps) {
    s << "a step dividing duration = " << duration << " s into at most " << kMaxSteps
      << " whole steps (a realization's road inputs are kept in memory, about 64 B per step)";
    return fail("time_step", time_step, s.str());
  }
  if (!(transient < duration - time_step * 0.5)) {
    if (set("transient") || !set("duration")) {
      s << "a number < duration = " << duration << " s (at least one step must be kept)";
      return fail("transient", transient, s.str());
    }
    s << "a number > transient = " << transient << " s (at least one step must be kept)";
    return fail("duration", duration, s.str());
  }
  // The half-step grid carries the road: the time step's Nyquist frequency must exceed f_c.
  if (!(road.cutoff_frequency < 0.5 / time_step)) {
    if (set("cutoff_frequency")) {
      s << "a cut-off [Hz] below the Nyquist frequency 1 / (2 time_step) = " << 0.5 / time_step
        << " Hz";
      return fail("cutoff_frequency", road.cutoff_frequency, s.str());
    }
    s << "a step < 1 / (2 cutoff_frequency) = " << 0.5 / road.cutoff_frequency
      << " s (the road cut-off must lie below the Nyquist frequency)";
    return fail("time_step", time_step, s.str());
  }
  return true;
}

}  // namespace halfcar
