# The `halfcar` executable: a dispatcher from subcommand to its Run function.
add_executable(halfcar main.cc evaluate_command.cc fit_command.cc simulate_command.cc
                       run_command.cc ranks.cc)
if(HALFCAR_WITH_MPI)
  # MPI first on the link line, so that the dynamic linker finds its MPI_Init before the
  # stand-ins sequential MUMPS (under Ipopt) defines under the same names.
  target_link_libraries(halfcar PRIVATE MPI::MPI_CXX)
endif()
target_link_libraries(halfcar PRIVATE halfcar_distributed halfcar_study CLI11::CLI11)
# build/src/halfcar, where the README and scripts/main.sh call it.
set_target_properties(halfcar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/src)
halfcar_set_warnings(halfcar)
install(TARGETS halfcar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
