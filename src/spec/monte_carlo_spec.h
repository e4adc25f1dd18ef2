#pragma once
// Reading the optional `monte_carlo` block of a spec into MonteCarloOptions: types here,
// ranges and couplings by MonteCarloOptions::IsValid, errors naming the JSON path.
#include "simulation/monte_carlo_options.h"
#include "spec/json_reader.h"

namespace halfcar {

// Reads the `monte_carlo` object (all keys optional) and finishes it (unknown keys rejected).
MonteCarloOptions ReadMonteCarloOptions(ObjectReader& block);

// Reads root["monte_carlo"] if present, else returns the defaults.
MonteCarloOptions ReadMonteCarloBlock(ObjectReader& root);

}  // namespace halfcar
