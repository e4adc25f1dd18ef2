# halfcar_mpi.so: the cluster over MPI as a plugin (distributed/cluster_backend.h), so that
# only a process an MPI launcher started loads Open MPI.
if(HALFCAR_WITH_MPI)
  halfcar_add_plugin(mpi SOURCES cluster_mpi.cc MODULES distributed LIBRARIES MPI::MPI_CXX)
  # The C API only: the deprecated C++ bindings are not used.
  target_compile_definitions(halfcar_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
