#include "spec/monte_carlo_spec.h"

namespace halfcar {

MonteCarloOptions ReadMonteCarloOptions(ObjectReader& block) {
  const NumberRule any = NumberRule::Any(), integer = NumberRule::Count(-1e18, 1e18);
  MonteCarloOptions o;
  o.realizations = block.IntegerOr("realizations", o.realizations, integer);
  o.duration = block.NumberOr("duration", o.duration, any);
  o.time_step = block.NumberOr("time_step", o.time_step, any);
  o.transient = block.NumberOr("transient", o.transient, any);
  const double seed = block.NumberOr("seed", static_cast<double>(o.seed), integer);
  o.seed = seed < 0 ? ~std::uint64_t{0} : static_cast<std::uint64_t>(seed);
  o.road.frequencies = block.IntegerOr("frequencies", o.road.frequencies, integer);
  o.road.cutoff_frequency = block.NumberOr("cutoff_frequency", o.road.cutoff_frequency, any);
  o.road.jitter = block.NumberOr("jitter", o.road.jitter, any);
  o.actuator = block.ChoiceOr("actuator", "active", {"active", "semi_active_clipped"}) == "active"
                   ? Actuator::kActive
                   : Actuator::kSemiActiveClipped;
  o.threads = block.IntegerOr("threads", o.threads, integer);
  block.Finish();
  std::string why;
  if (!o.IsValid(&why, [&](std::string_view key) { return block.Has(key); })) block.Reject(why);
  return o;
}

MonteCarloOptions ReadMonteCarloBlock(ObjectReader& root) {
  const nlohmann::json* block = root.Find("monte_carlo");
  if (block == nullptr) return {};
  ObjectReader reader(*block, root.PathOf("monte_carlo"));
  return ReadMonteCarloOptions(reader);
}

}  // namespace halfcar
