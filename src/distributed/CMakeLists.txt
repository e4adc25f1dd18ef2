# The ranks of an MPI job: rank 0 spreads batches of tasks over every rank, the others serve
# them (docs/parallel.md). Built without MPI it is a cluster of one rank. MPI stays in this
# module: nothing below it links MPI.
if(HALFCAR_WITH_MPI)
  halfcar_add_module(distributed
    SOURCES cluster_mpi.cc
    DEPENDS base
    LIBRARIES MPI::MPI_CXX)
  # The C API only: the deprecated C++ bindings are not used.
  target_compile_definitions(halfcar_distributed PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  halfcar_add_module(distributed
    SOURCES cluster_local.cc
    DEPENDS base)
endif()
