find_package(GTest REQUIRED)
include(GoogleTest)

# halfcar_add_test(<name>_test [extra libs...]) in tests/<module>/: one test file = one
# executable. Tests may link any layer (the shared seed-vehicle fixture reads the shipped
# spec through the spec layer); the layer rules bind src/ only.
function(halfcar_add_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE halfcar_study GTest::gtest GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HALFCAR_BINARY="$<TARGET_FILE:halfcar>")
  halfcar_set_warnings(${name})
  add_dependencies(${name} halfcar)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(module base numerics model linearization control response solver road simulation
               optimization fitting spec report study cli layers install schema)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(HALFCAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
