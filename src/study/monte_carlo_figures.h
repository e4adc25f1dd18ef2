#pragma once
// The Monte Carlo part of a sweep study (paper Figs. 9-13): the nonlinear half car simulated
// with the equivalent-linear gains at each (x, series) pair, its rms with sampling error next
// to the equivalent-linear and band-limited linear rms. Each simulation is kept in the
// evaluation store like a design evaluation, so a resumed run repeats none.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/evaluation_store.h"
#include "spec/study_spec.h"

namespace halfcar {

struct MonteCarloFiguresResult {
  nlohmann::json summary;  // per point: rms, standard error, linear references
  long simulations = 0, computed = 0, from_store = 0;
  std::vector<std::string> warnings;
};

// Writes <figure>.csv/.gp/.png per figure (columns: x, then per series value the
// equivalent-linear, band-limited linear, simulated rms and its standard error) and, if
// asked, <psd_figure>.csv/.png. Throws SolverError if a simulation diverges.
MonteCarloFiguresResult RunMonteCarloFigures(const StudySpec& spec, EvaluationStore& store,
                                             const std::string& dir, bool plots, bool progress);

}  // namespace halfcar
