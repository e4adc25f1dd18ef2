# Install rules and the CMake package config: after `cmake --install`, a downstream project
# does find_package(halfcar) and links halfcar::solver (the equivalent-linear solver and
# everything below it), halfcar::simulation, halfcar::study, ...
include(CMakePackageConfigHelpers)
install(EXPORT halfcarTargets NAMESPACE halfcar::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/halfcar)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/halfcarConfig.cmake.in
  ${PROJECT_BINARY_DIR}/halfcarConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/halfcar)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/halfcarConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/halfcarConfig.cmake
              ${PROJECT_BINARY_DIR}/halfcarConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/halfcar)
