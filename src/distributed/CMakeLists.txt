# The ranks of an MPI job: rank 0 spreads batches of tasks over every rank, the others serve
# them (docs/parallel.md). The MPI side is the plugin src/plugins/mpi, loaded only by a
# process an MPI launcher started; nothing else links MPI. Built without MPI it is always a
# cluster of one rank.
halfcar_add_module(distributed
  SOURCES cluster.cc
  DEPENDS base
  INTERNAL_HEADERS cluster_backend.h)
if(HALFCAR_WITH_MPI)
  target_compile_definitions(halfcar_distributed PRIVATE HALFCAR_WITH_MPI)
endif()
