#pragma once
// Settings of a Monte Carlo validation run, the optional `monte_carlo` block of a spec.
// Every key has a default (docs/simulation.md); reading validates ranges and the couplings
// between keys, throwing InputError with the JSON path of the offending value.
#include <cstdint>
#include <string>

#include "io/json_reader.h"
#include "road/road_profile.h"

namespace halfcar {

// How the demanded control force reaches the suspension.
enum class Actuator {
  kActive,             // the force as designed
  kSemiActiveClipped,  // the demanded force when it dissipates (u * stroke velocity <= 0), else 0
};

std::string ToString(Actuator actuator);

struct MonteCarloOptions {
  int realizations = 20;      // R >= 2 independent road realizations (sampling error ~ 1/sqrt(R))
  double duration = 100;      // [s] simulated time per realization, transient included
  double time_step = 1e-3;    // [s] fixed RK4 step; road and feedforward sampled at half steps
  double transient = 10;      // [s] discarded start (the state starts at rest)
  std::uint64_t seed = 1;     // realization i draws from seed_seq{seed, i}
  RoadSpectrumOptions road;   // N = 1000 lines up to 100 Hz, jitter 0.05 dw (the paper's)
  Actuator actuator = Actuator::kActive;
  int threads = 0;            // worker threads, 0 = all hardware threads

  int steps() const;           // duration / time_step
  int transient_steps() const; // first step that enters the statistics
};

// Reads the `monte_carlo` object (all keys optional) and finishes it (unknown keys rejected).
MonteCarloOptions ReadMonteCarloOptions(io::ObjectReader& block);

// Reads root["monte_carlo"] if present, else returns the defaults.
MonteCarloOptions ReadMonteCarloBlock(io::ObjectReader& root);

}  // namespace halfcar
