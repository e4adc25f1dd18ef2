// What the commands that use every rank of an MPI job share.
#include <iostream>

#include "base/errors.h"
#include "cli/command.h"

namespace halfcar {

void PrintRankError(const std::string& command, const Cluster& cluster,
                    const std::exception_ptr& error) {
  const std::string prefix = "halfcar " + command + ": rank " + std::to_string(cluster.rank());
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    std::cerr << prefix << ": error: " << e.what() << "\n";
  } catch (const SolverError& e) {
    std::cerr << prefix << ": solver failed: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << prefix << ": internal error: " << e.what() << "\n";
  }
}

void ServeOrAbort(const std::string& command, const Cluster& cluster, TaskFunction function,
                  int threads) {
  try {
    cluster.Serve(std::move(function), threads);
  } catch (...) {
    PrintRankError(command, cluster, std::current_exception());
    cluster.Abort(1);
  }
}

}  // namespace halfcar
