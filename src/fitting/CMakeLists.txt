target_sources(halfcar_lib PRIVATE
  loop_data.cc fit_parameters.cc fit_options.cc fit_quality.cc initial_guess.cc
  bouc_wen_fit.cc synthetic_loops.cc fit_spec.cc fit_report.cc loop_plot.cc)
target_link_libraries(halfcar_lib PUBLIC Ceres::ceres)

# Writes synthetic test-rig loops (scripts/make_fit_data.sh makes the shipped data with it).
add_executable(halfcar_make_loops tools/make_loops.cc)
target_link_libraries(halfcar_make_loops PRIVATE halfcar_lib CLI11::CLI11)
target_compile_options(halfcar_make_loops PRIVATE -Wall -Wextra)
