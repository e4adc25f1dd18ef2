#pragma once
// The ranks of an MPI job as halfcar uses them: rank 0 runs the command and spreads its
// batches of tasks over every rank, the other ranks serve those tasks until rank 0 is done.
// A process not started by an MPI launcher (mpirun, srun), or a build without MPI, is a
// cluster of one rank that never loads MPI; a launched one loads the MPI plugin
// (src/plugins/mpi, distributed/cluster_backend.h).
#include <memory>

#include "base/task_executor.h"

namespace halfcar {

// What the ranks found when each had read its inputs.
struct ClusterAgreement {
  bool all_ok = true;   // every rank succeeded
  bool root_ok = true;  // rank 0 succeeded
};

class ClusterBackend;

class Cluster {
 public:
  // Joins the MPI job (MPI_Init_thread) when an MPI launcher started this process; throws
  // InstallationError when the MPI plugin cannot be loaded then.
  Cluster(int* argc, char*** argv);
  ~Cluster();  // leaves it (MPI_Finalize)
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // More than one rank: rank 0 leads, the others serve.
  bool distributed() const { return size_ > 1; }
  // Ranks sharing this rank's node (1 without MPI).
  int ranks_on_node() const { return ranks_on_node_; }
  // Hardware threads of this node divided among its ranks (at least 1).
  int DefaultThreadsPerRank() const;

  // Collective: every rank tells whether its setup (reading the spec, ...) succeeded.
  ClusterAgreement Agree(bool ok) const;
  // Rank 0: computes with `function` on `threads` threads of every rank, the other ranks
  // serving through Serve. Destroying it releases them.
  std::unique_ptr<TaskExecutor> MakeExecutor(TaskFunction function, int threads) const;
  // Ranks other than 0: computes rank 0's tasks with `function` on `threads` threads until
  // rank 0's executor is destroyed.
  void Serve(TaskFunction function, int threads) const;
  // Ends every rank of the job with `code` (after a failure only some ranks saw).
  [[noreturn]] void Abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  int ranks_on_node_ = 1;
  std::unique_ptr<ClusterBackend> backend_;  // the joined MPI job, if any
};

}  // namespace halfcar
