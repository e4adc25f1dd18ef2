target_sources(halfcar PRIVATE main.cc evaluate_command.cc fit_command.cc simulate_command.cc run_command.cc)
