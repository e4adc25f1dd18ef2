# Single-objective and Pareto optimization: Ipopt, NLopt, pagmo2 NSGA-II (as the plugin
# src/plugins/nsga2, loaded on first use).
halfcar_add_module(optimization
  SOURCES problem.cc central_difference_gradient.cc evaluation_tracker.cc ipopt_backend.cc
          nlopt_backend.cc nsga2_backend.cc optimizer.cc pareto_front.cc pareto.cc
  DEPENDS base
  LIBRARIES Eigen3::Eigen PkgConfig::IPOPT NLopt::nlopt Threads::Threads ${CMAKE_DL_LIBS})
# Where nsga2_backend.cc finds the plugin: next to the calling executable or extension, the
# install tree's plugin directory relative to bin/ and absolute, or the build tree's.
file(RELATIVE_PATH _halfcar_bin_to_plugins ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${HALFCAR_PLUGIN_DIR})
set_source_files_properties(nsga2_backend.cc PROPERTIES COMPILE_DEFINITIONS
  "HALFCAR_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";HALFCAR_BUILD_PLUGIN_DIR=\"${PROJECT_BINARY_DIR}/${HALFCAR_PLUGIN_DIR}\";HALFCAR_INSTALL_PLUGIN_DIR=\"${CMAKE_INSTALL_PREFIX}/${HALFCAR_PLUGIN_DIR}\";HALFCAR_RELATIVE_PLUGIN_DIR=\"${_halfcar_bin_to_plugins}\"")
