// Cluster without MPI: always one rank, which computes everything on its own threads.
#include "distributed/cluster.h"

#include <algorithm>
#include <cstdlib>
#include <thread>

namespace halfcar {

Cluster::Cluster(int*, char***) {}

Cluster::~Cluster() = default;

int Cluster::DefaultThreadsPerRank() const {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ClusterAgreement Cluster::Agree(bool ok) const { return {ok, ok}; }

std::unique_ptr<TaskExecutor> Cluster::MakeExecutor(TaskFunction function, int threads) const {
  return std::make_unique<LocalTaskExecutor>(std::move(function), threads);
}

void Cluster::Serve(TaskFunction, int) const {}

void Cluster::Abort(int code) const { std::exit(code); }

}  // namespace halfcar
