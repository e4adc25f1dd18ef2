# One library with the physics and numerics; the CLI is a thin executable over it.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.h @ONLY)

add_library(halfcar_lib STATIC)
set_target_properties(halfcar_lib PROPERTIES OUTPUT_NAME halfcar)
target_include_directories(halfcar_lib PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(halfcar_lib PRIVATE -Wall -Wextra)
target_link_libraries(halfcar_lib PUBLIC
  Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers
  ${SLICOT_LIBRARY} LAPACK::LAPACK BLAS::BLAS gfortran)

# Each module lists its own sources with target_sources(halfcar_lib ...).
foreach(module io numerics model linearization control response road simulation
               fitting optimization study)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

add_executable(halfcar)
add_subdirectory(cli)
target_link_libraries(halfcar PRIVATE halfcar_lib CLI11::CLI11)
target_compile_options(halfcar PRIVATE -Wall -Wextra)
