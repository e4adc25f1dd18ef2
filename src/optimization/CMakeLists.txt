# Single-objective and Pareto optimization: Ipopt, NLopt, pagmo2 NSGA-II.
halfcar_add_module(optimization
  SOURCES problem.cc central_difference_gradient.cc evaluation_tracker.cc ipopt_backend.cc
          nlopt_backend.cc nsga2_backend.cc optimizer.cc pareto_front.cc pareto.cc
  DEPENDS base
  LIBRARIES Eigen3::Eigen PkgConfig::IPOPT NLopt::nlopt Pagmo::pagmo Threads::Threads)
