# Single-objective and Pareto optimization: Ipopt (as the plugin src/plugins/ipopt), NLopt,
# pagmo2 NSGA-II (as the plugin src/plugins/nsga2); the plugins are loaded on first use.
halfcar_add_module(optimization
  SOURCES problem.cc central_difference_gradient.cc evaluation_tracker.cc optimizer_backend.cc
          ipopt_backend.cc
          nlopt_backend.cc nsga2_backend.cc optimizer.cc pareto_front.cc pareto.cc
          output_space_mapping.cc
  DEPENDS base
  LIBRARIES Eigen3::Eigen NLopt::nlopt Threads::Threads
  INTERNAL_HEADERS evaluation_tracker.h optimizer_backend.h ipopt_backend.h nlopt_backend.h
                   nsga2_backend.h ipopt_plugin_abi.h nsga2_plugin_abi.h)
