halfcar_add_test(evaluate_cli_test)
halfcar_add_test(fit_command_test)
halfcar_add_test(from_fit_cli_test)
halfcar_add_test(run_command_test)
halfcar_add_test(simulate_command_test)
halfcar_add_test(study_outcomes_cli_test)
halfcar_add_test(enumeration_sweep_cli_test)
halfcar_add_test(from_fit_provenance_cli_test)
halfcar_add_test(plausibility_cli_test)
halfcar_add_test(simulate_deviation_cli_test)
halfcar_add_test(compare_command_test)
halfcar_add_test(plots_cli_test)
halfcar_add_test(report_command_test)

# Under mpirun: every test starts `mpirun -n 2` or `-n 3` itself (`mpi` label; tests/CMakeLists.txt
# says what the sanitizer build changes for them). One label: gtest_discover_tests passes each
# property value on as a list, so a value with a `;` would split into other properties.
if(HALFCAR_WITH_MPI)
  add_executable(mpi_cli_test mpi_cli_test.cc)
  target_link_libraries(mpi_cli_test PRIVATE halfcar_study GTest::gtest halfcar_test_main)
  target_include_directories(mpi_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  string(REPLACE ";" " " mpiexec_flags "${HALFCAR_MPIEXEC_FLAGS}")
  target_compile_definitions(mpi_cli_test PRIVATE
    HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HALFCAR_BINARY="$<TARGET_FILE:halfcar>"
    HALFCAR_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    HALFCAR_MPIEXEC_FLAGS="${mpiexec_flags}")
  halfcar_set_warnings(mpi_cli_test)
  halfcar_test_requires_all(mpi_cli_test)
  add_dependencies(mpi_cli_test halfcar)
  gtest_discover_tests(mpi_cli_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS mpi TIMEOUT 600 ${HALFCAR_MPI_SANITIZE_PROPERTIES})
endif()
