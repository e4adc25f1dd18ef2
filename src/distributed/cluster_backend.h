#pragma once
// The interface between distributed/cluster.cc and the MPI plugin (src/plugins/mpi), the one
// part of halfcar that links MPI. Open MPI with its runtime, hwloc and libevent cost about a
// fifth of every process's start-up; as a plugin it is loaded only by a process that an MPI
// launcher started. Like the fit plugin's, this interface passes halfcar's own types (task
// functions and executors), so its version names this version of halfcar and the compiler.
#include <memory>
#include <string>

#include "base/task_executor.h"
#include "base/version.h"
#include "distributed/cluster.h"

namespace halfcar {

// One joined MPI job, as Cluster uses it (cluster.h says what each call does).
class ClusterBackend {
 public:
  virtual ~ClusterBackend() = default;  // leaves the job (MPI_Finalize)
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual int ranks_on_node() const = 0;
  virtual ClusterAgreement Agree(bool ok) const = 0;
  virtual std::unique_ptr<TaskExecutor> MakeExecutor(TaskFunction function,
                                                     int threads) const = 0;
  virtual void Serve(TaskFunction function, int threads) const = 0;
  [[noreturn]] virtual void Abort(int code) const = 0;
};

// The plugin's interface version: "halfcar-mpi-abi-1 <version> <compiler>".
inline std::string MpiPluginAbi() {
  return std::string("halfcar-mpi-abi-1 ") + kVersion + " " + __VERSION__;
}

extern "C" {
typedef const char* (*HalfcarMpiAbiFunction)(void);
// Joins the job (MPI_Init_thread); the caller owns the result. Ends the process itself, with
// a message, when MPI cannot be initialized as halfcar needs it.
typedef ClusterBackend* (*HalfcarMpiJoinFunction)(int* argc, char*** argv);
}

}  // namespace halfcar
