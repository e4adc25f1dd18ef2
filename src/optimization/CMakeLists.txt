find_package(Pagmo REQUIRED)
target_sources(halfcar_lib PRIVATE
  problem.cc central_difference_gradient.cc evaluation_tracker.cc ipopt_backend.cc
  nlopt_backend.cc optimizer.cc pareto_front.cc pareto.cc)
target_link_libraries(halfcar_lib PUBLIC PkgConfig::IPOPT NLopt::nlopt Pagmo::pagmo)
