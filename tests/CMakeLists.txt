find_package(GTest REQUIRED)
include(GoogleTest)

# halfcar_add_test(<module>/<name>_test [extra libs...]): one test file = one executable.
function(halfcar_add_test path)
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cc)
  target_link_libraries(${name} PRIVATE halfcar_lib GTest::gtest GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HALFCAR_BINARY="$<TARGET_FILE:halfcar>")
  add_dependencies(${name} halfcar)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(module io numerics model linearization control response road simulation
               fitting optimization study cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
