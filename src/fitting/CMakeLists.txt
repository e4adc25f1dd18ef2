# Bouc–Wen parameters fitted to measured force–displacement loops: data, options, initial
# guess, quality measures. The Ceres solve itself is the plugin src/plugins/ceres_fit; this
# module uses only Ceres's header-only Jet (loop_residual.h), so whatever links it loads no
# Ceres library.
halfcar_add_module(fitting
  SOURCES loop_data.cc fit_parameters.cc fit_options.cc fit_quality.cc initial_guess.cc
          bouc_wen_fit.cc synthetic_loops.cc fit_plausibility.cc
  DEPENDS model
  LIBRARIES Ceres::ceres
  INTERNAL_HEADERS fit_plugin_abi.h loop_residual.h)

# Writes synthetic test-rig loops (scripts/make_fit_data.sh makes the shipped data with it).
add_executable(halfcar_make_loops tools/make_loops.cc)
target_link_libraries(halfcar_make_loops PRIVATE halfcar_fitting CLI11::CLI11)
halfcar_set_warnings(halfcar_make_loops)
