#include "spec/monte_carlo_spec.h"

namespace halfcar {

MonteCarloOptions ReadMonteCarloOptions(ObjectReader& block) {
  MonteCarloOptions o;
  o.realizations = block.IntegerOr("realizations", o.realizations);
  o.duration = block.NumberOr("duration", o.duration);
  o.time_step = block.NumberOr("time_step", o.time_step);
  o.transient = block.NumberOr("transient", o.transient);
  // Seeds are whole numbers JSON represents exactly (up to 2^53).
  const double seed = block.NumberOr("seed", static_cast<double>(o.seed),
                                     NumberRule::Count(0, 9007199254740992.0));
  o.seed = static_cast<std::uint64_t>(seed);
  o.road.frequencies = block.IntegerOr("frequencies", o.road.frequencies);
  o.road.cutoff_frequency = block.NumberOr("cutoff_frequency", o.road.cutoff_frequency);
  o.road.jitter = block.NumberOr("jitter", o.road.jitter);
  o.actuator = block.ChoiceOr("actuator", "active", {"active", "semi_active_clipped"}) == "active"
                   ? Actuator::kActive
                   : Actuator::kSemiActiveClipped;
  o.threads = block.IntegerOr("threads", o.threads);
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
