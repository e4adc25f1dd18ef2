#pragma once
// Settings of a Monte Carlo validation run (the optional `monte_carlo` block of a spec; the
// field names are the spec's keys). Every field has a default (docs/simulation.md).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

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

  // Most time steps in one realization (duration / time_step).
  static constexpr double kMaxSteps = 2e7;
  // Most steps whose time histories realization 0 may keep (`simulate --histories`): about
  // 1 kB per step in memory and 260 B in the CSV files, so 2e6 steps are about 2 GB.
  static constexpr double kMaxHistorySteps = 2e6;
  // "" if realization 0's histories may be kept; otherwise why not (for "<option>: ...").
  std::string HistoryLimitProblem() const;
  // Ranges of every field and their couplings: time_step divides duration into at most 2e7
  // whole steps, at least one step follows the transient, and the road cut-off lies below the
  // Nyquist frequency of the time step. On failure *why names the field by its spec key
  // ("transient: 100 is not allowed (expected ...)"). A coupling blames the field `given`
  // reports as set by the caller when only one of the pair is (defaults are not to blame).
  bool IsValid(std::string* why,
               const std::function<bool(std::string_view)>& given = nullptr) const;
};

}  // namespace halfcar
