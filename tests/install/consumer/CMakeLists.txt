# A downstream project of an installed halfcar (tests/install/run_consumer.sh): the CAREX
# collection by the Schur route, which loads the SLICOT plugin at run time. CAREX's
# generator BB01AD is SLICOT's, so this program links SLICOT itself; halfcar's own solves go
# through its plugin.
cmake_minimum_required(VERSION 3.25)
project(halfcar_carex_consumer LANGUAGES CXX)
set(HALFCAR_SOURCE_DIR "" CACHE PATH "halfcar's source tree (tests/support/carex.*)")
find_package(halfcar 0.8 REQUIRED)
find_library(SLICOT_LIBRARY slicot REQUIRED)
add_executable(carex_schur carex_schur.cc ${HALFCAR_SOURCE_DIR}/tests/support/carex.cc)
target_include_directories(carex_schur PRIVATE ${HALFCAR_SOURCE_DIR}/tests)
target_link_libraries(carex_schur PRIVATE halfcar::control ${SLICOT_LIBRARY})

# Every installed header compiles against the installed tree: none includes a header the
# install leaves out (the modules' INTERNAL_HEADERS, cmake/HalfcarModule.cmake).
get_filename_component(halfcar_prefix "${halfcar_DIR}/../../.." ABSOLUTE)
file(GLOB_RECURSE installed_headers RELATIVE "${halfcar_prefix}/include/halfcar"
     "${halfcar_prefix}/include/halfcar/*.h")
set(all_headers "")
foreach(header IN LISTS installed_headers)
  string(APPEND all_headers "#include \"${header}\"\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/installed_headers.cc "${all_headers}")
add_library(installed_headers OBJECT ${CMAKE_CURRENT_BINARY_DIR}/installed_headers.cc)
target_link_libraries(installed_headers PRIVATE halfcar::study halfcar::distributed)
