// The NSGA-II plugin: pagmo2's NSGA-II behind the C interface of
// optimization/nsga2_plugin_abi.h. Built as a loadable module (halfcar_nsga2.so) that only
// optimization/nsga2_backend.cc opens, on the first NSGA-II run.
#include <algorithm>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "optimization/nsga2_plugin_abi.h"

namespace {

// Thrown through pagmo when the host's callback failed; the host holds the real error.
struct HostFailed : std::exception {
  const char* what() const noexcept override { return "the host's evaluation failed"; }
};

// pagmo's view of the problem: the unit box, every objective minimized; the host evaluates.
struct UnitBoxProblem {
  const HalfcarNsga2Request* request = nullptr;

  pagmo::vector_double batch_fitness(const pagmo::vector_double& decisions) const {
    const auto n = static_cast<size_t>(request->variables);
    const size_t count = n == 0 ? 0 : decisions.size() / n;
    pagmo::vector_double values(count * static_cast<size_t>(request->objectives));
    if (request->batch_objectives(request->host, decisions.data(), count, values.data()) != 0) {
      throw HostFailed();
    }
    return values;
  }
  pagmo::vector_double fitness(const pagmo::vector_double& decision) const {
    return batch_fitness(decision);
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const auto n = static_cast<size_t>(request->variables);
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
  pagmo::vector_double::size_type get_nobj() const {
    return static_cast<pagmo::vector_double::size_type>(request->objectives);
  }
  std::string get_name() const { return "halfcar design problem"; }
};

}  // namespace

extern "C" {

__attribute__((visibility("default"))) const char* halfcar_nsga2_abi(void) {
  return HALFCAR_NSGA2_ABI;
}

__attribute__((visibility("default"))) int halfcar_nsga2_evolve(
    const HalfcarNsga2Request* request, double* final_decisions, char* error,
    size_t error_size) {
  try {
    pagmo::problem udp{UnitBoxProblem{request}};
    // The initial population and every generation's offspring are evaluated as batches.
    const pagmo::bfe batch{pagmo::member_bfe{}};
    pagmo::population population(udp, batch,
                                 static_cast<pagmo::population::size_type>(request->population),
                                 request->seed);
    pagmo::nsga2 nsga2(static_cast<unsigned>(request->generations),
                       request->crossover_probability, request->crossover_distribution,
                       request->mutation_probability, request->mutation_distribution,
                       request->seed);
    nsga2.set_bfe(batch);
    pagmo::algorithm algorithm{nsga2};
    population = algorithm.evolve(population);
    double* out = final_decisions;
    for (const pagmo::vector_double& x : population.get_x()) out = std::copy(x.begin(), x.end(), out);
    return 0;
  } catch (const HostFailed&) {
    return 1;
  } catch (const std::exception& e) {
    if (error_size > 0) {
      const size_t length = std::min(std::strlen(e.what()), error_size - 1);
      std::memcpy(error, e.what(), length);
      error[length] = '\0';
    }
    return 2;
  }
}

}  // extern "C"
