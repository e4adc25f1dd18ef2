#include "distributed/cluster.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

#include "base/errors.h"
#include "base/plugin_loader.h"
#include "distributed/cluster_backend.h"

namespace halfcar {
namespace {

#ifdef HALFCAR_WITH_MPI
// Environment variables by which MPI launchers (mpirun, srun with PMI or PMIx) mark the
// processes they start.
bool LaunchedByMpiLauncher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name)) return true;
  }
  return false;
}

// The plugin's entry point. Opened with RTLD_GLOBAL: Open MPI loads its own components,
// which look for the MPI library's symbols in the global scope.
HalfcarMpiJoinFunction MpiJoin() {
  const OpenedPlugin plugin = OpenPlugin("halfcar_mpi.so", "the MPI plugin", "halfcar_mpi_abi",
                                         MpiPluginAbi(), {"halfcar_mpi_join"}, /*global=*/true);
  if (plugin.handle == nullptr) throw InstallationError(plugin.error);
  return reinterpret_cast<HalfcarMpiJoinFunction>(plugin.Symbol("halfcar_mpi_join"));
}
#endif

}  // namespace

Cluster::Cluster([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#ifdef HALFCAR_WITH_MPI
  if (!LaunchedByMpiLauncher()) return;
  backend_.reset(MpiJoin()(argc, argv));
  rank_ = backend_->rank();
  size_ = backend_->size();
  ranks_on_node_ = backend_->ranks_on_node();
#endif
}

Cluster::~Cluster() = default;

int Cluster::DefaultThreadsPerRank() const {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, hardware / std::max(1, ranks_on_node_));
}

ClusterAgreement Cluster::Agree(bool ok) const {
  if (size_ == 1) return {ok, ok};
  return backend_->Agree(ok);
}

std::unique_ptr<TaskExecutor> Cluster::MakeExecutor(TaskFunction function, int threads) const {
  if (size_ == 1) return std::make_unique<LocalTaskExecutor>(std::move(function), threads);
  return backend_->MakeExecutor(std::move(function), threads);
}

void Cluster::Serve(TaskFunction function, int threads) const {
  if (size_ == 1 || rank_ == 0) return;
  backend_->Serve(std::move(function), threads);
}

void Cluster::Abort(int code) const {
  if (backend_) backend_->Abort(code);
  std::exit(code);
}

}  // namespace halfcar
