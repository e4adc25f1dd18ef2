#pragma once
// The Monte Carlo values of the outputs `simulate` gives (the output table's rows marked
// kSimulate, solver/output_table.h), from the pooled statistics of the realizations: each is
// the row's formula applied to one pooled statistic (an rms, a fraction of time, a count per
// km, a mean fourth power), so its standard error follows by the delta method and its 95 %
// interval by mapping the statistic's interval through the formula (each is increasing in
// its statistic).
#include <memory>
#include <vector>

#include "simulation/monte_carlo.h"
#include "solver/output_table.h"

namespace halfcar {

struct SimulatedOutputs {
  std::shared_ptr<const OutputLayout> layout;
  // layout->value_count() each; NaN for the outputs simulate does not give.
  std::vector<double> value, standard_error, lower, upper;

  // Whether simulate gives this entry.
  static bool Simulated(const OutputLayout::Entry& e) {
    return e.declaration().group == OutputGroup::kResponse &&
           (e.declaration().commands & kSimulate) != 0;
  }
};

SimulatedOutputs SimulatedOutputValues(const Design& design, const MonteCarloResult& result);

}  // namespace halfcar
