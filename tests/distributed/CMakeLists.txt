# The cluster executor: as one process, and under mpirun with 2 and 3 ranks (`mpi` label,
# also `long`; tests/CMakeLists.txt says what the sanitizer build changes for them).
add_executable(cluster_executor_test cluster_executor_test.cc)
target_link_libraries(cluster_executor_test PRIVATE halfcar_distributed GTest::gtest)
halfcar_set_warnings(cluster_executor_test)
if(HALFCAR_WITH_MPI)
  add_dependencies(cluster_executor_test halfcar_mpi)  # its Cluster loads the MPI plugin under mpirun
endif()
add_test(NAME ClusterExecutor.OneProcess COMMAND cluster_executor_test)
if(HALFCAR_WITH_MPI)
  foreach(ranks 2 3)
    add_test(NAME ClusterExecutor.MpirunWith${ranks}Ranks
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${HALFCAR_MPIEXEC_FLAGS}
                     $<TARGET_FILE:cluster_executor_test>)
    set_tests_properties(ClusterExecutor.MpirunWith${ranks}Ranks PROPERTIES
                         LABELS "mpi;long" TIMEOUT 300 ENVIRONMENT "${HALFCAR_MPI_TEST_ENVIRONMENT}"
                         ${HALFCAR_MPI_SANITIZE_PROPERTIES})
  endforeach()
endif()
