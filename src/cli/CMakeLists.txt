# The `halfcar` executable: a dispatcher from subcommand to its Run function.
add_executable(halfcar main.cc evaluate_command.cc fit_command.cc simulate_command.cc
                       run_command.cc)
target_link_libraries(halfcar PRIVATE halfcar_study CLI11::CLI11)
halfcar_set_warnings(halfcar)
install(TARGETS halfcar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
