# halfcar_ceres_fit.so: the Ceres solve of the fit as a plugin (fitting/fit_plugin_abi.h), so
# that only a fit loads Ceres's sparse back ends and glog.
halfcar_add_plugin(ceres_fit SOURCES ceres_fit.cc MODULES fitting LIBRARIES Ceres::ceres)
# Built with whatever links report (which runs fits): src/report/CMakeLists.txt.

# Debian's Ceres is the static libceres.a, whose objects share Eigen's inline functions with
# ours: the plugin is built only when Eigen allocates here as it does there
# (tools/eigen_agreement_check.cc says how they could differ; cmake/HalfcarSanitize.cmake
# makes the sanitizer build agree). The check is a program linked as the plugin is, run once.
add_executable(halfcar_eigen_agreement_check tools/eigen_agreement_check.cc)
target_link_libraries(halfcar_eigen_agreement_check PRIVATE Ceres::ceres)
halfcar_set_warnings(halfcar_eigen_agreement_check)
set(stamp ${CMAKE_CURRENT_BINARY_DIR}/eigen_agreement_check.ok)
add_custom_command(
  OUTPUT ${stamp}
  COMMAND sh -c "ASAN_OPTIONS=detect_leaks=0 \"$0\" || { echo 'Eigen allocates differently in this build than in libceres.a: compile without -mavx/-march flags that change EIGEN_MAX_ALIGN_BYTES, and with EIGEN_MALLOC_ALREADY_ALIGNED=1 under the sanitizers (src/plugins/ceres_fit/tools/eigen_agreement_check.cc)' >&2; exit 1; }"
          $<TARGET_FILE:halfcar_eigen_agreement_check>
  COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
  DEPENDS halfcar_eigen_agreement_check
  COMMENT "Checking that Eigen allocates in this build as in libceres.a"
  VERBATIM)
add_custom_target(halfcar_eigen_agreement DEPENDS ${stamp})
add_dependencies(halfcar_ceres_fit halfcar_eigen_agreement)
