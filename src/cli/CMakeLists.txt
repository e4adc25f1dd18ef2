# The `halfcar` executable: a dispatcher from subcommand to its Run function.
add_executable(halfcar main.cc evaluate_command.cc outputs_command.cc fit_command.cc simulate_command.cc
                       run_command.cc compare_command.cc ranks.cc
                       report_command.cc)
target_link_libraries(halfcar PRIVATE halfcar_distributed halfcar_study CLI11::CLI11)
if(HALFCAR_WITH_MPI)
  add_dependencies(halfcar halfcar_mpi)  # the MPI plugin, for runs under mpirun
endif()
# Only the libraries the executable calls become its dependencies: halfcar_fitting links
# Ceres for its header-only Jet, and the start-up must not pay for Ceres's libraries whatever
# the compiler's default (Debian's GCC passes --as-needed, clang and sanitizer builds do not;
# the sanitizer runtime must stay needed, so those keep the default).
if(NOT HALFCAR_SANITIZE)
  target_link_options(halfcar PRIVATE LINKER:--as-needed)
endif()
# build/src/halfcar, where the README and scripts/main.sh call it.
set_target_properties(halfcar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/src)
halfcar_set_warnings(halfcar)
install(TARGETS halfcar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
