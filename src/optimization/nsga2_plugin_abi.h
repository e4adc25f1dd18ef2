#pragma once
// The C interface between halfcar and its NSGA-II plugin (src/plugins/nsga2), the one part of
// halfcar that links pagmo2. pagmo's static initialisation (its serialization registry, TBB)
// cost most of every process's start-up; as a plugin it is loaded only by the first NSGA-II
// run. The plugin knows nothing of halfcar's problems: it evolves a population in the unit box
// and asks the host for the objective values of each batch of decision vectors.
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// Bumped whenever a struct or function below changes; the host refuses a plugin whose
// halfcar_nsga2_abi() differs from its own (a stale install next to a new build, say).
#define HALFCAR_NSGA2_ABI "halfcar-nsga2-abi-1"

typedef struct HalfcarNsga2Request {
  int variables;      // dimension of the unit box [0, 1]^variables
  int objectives;     // values per decision vector, all minimized
  int population;     // a multiple of 4, at least 8 (pagmo's NSGA-II)
  int generations;
  unsigned seed;
  double crossover_probability, crossover_distribution;  // SBX: cr, eta_c
  double mutation_probability, mutation_distribution;    // polynomial: m, eta_m
  void* host;
  // Objective values of `count` decision vectors (row-major, count x variables) into
  // `values` (count x objectives). Returns 0, or nonzero when the host failed: the host keeps
  // its own error and the plugin stops the evolution.
  int (*batch_objectives)(void* host, const double* decisions, size_t count, double* values);
} HalfcarNsga2Request;

// The plugin's interface version: HALFCAR_NSGA2_ABI as the plugin was built.
typedef const char* (*HalfcarNsga2AbiFunction)(void);

// Evolves the population and writes its final decision vectors (population x variables) to
// `final_decisions`. Returns 0; 1 when the host's callback failed; 2 when pagmo failed, with
// its message (truncated to error_size - 1 bytes) in `error`.
typedef int (*HalfcarNsga2EvolveFunction)(const HalfcarNsga2Request* request,
                                           double* final_decisions, char* error,
                                           size_t error_size);

#ifdef __cplusplus
}
#endif
