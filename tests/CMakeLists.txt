find_package(GTest REQUIRED)
include(GoogleTest)

# halfcar_add_test(<name>_test [extra libs...]) in tests/<module>/: one test file = one
# executable. Tests may link any layer (the shared seed-vehicle fixture reads the shipped
# spec through the spec layer); the layer rules bind src/ only.
# main() of every test executable (support/test_main.cc): GoogleTest with TMPDIR in a scratch
# directory of the process's own, removed when its tests pass.
add_library(halfcar_test_main STATIC support/test_main.cc)
target_link_libraries(halfcar_test_main PUBLIC GTest::gtest)
halfcar_set_warnings(halfcar_test_main)

# With HALFCAR_REQUIRE_ALL a test that cannot run here fails instead of skipping (a skip is a
# test left out): support/skip.h's HALFCAR_SKIP_TEST.
function(halfcar_test_requires_all target)
  if(HALFCAR_REQUIRE_ALL)
    target_compile_definitions(${target} PRIVATE HALFCAR_REQUIRE_ALL)
  endif()
endfunction()

function(halfcar_add_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE halfcar_study GTest::gtest halfcar_test_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HALFCAR_BINARY="$<TARGET_FILE:halfcar>")
  halfcar_set_warnings(${name})
  add_dependencies(${name} halfcar)
  halfcar_test_requires_all(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

if(HALFCAR_WITH_MPI)
  # Tests that start mpirun: Open MPI refuses to run as root unless told it may, and on a
  # machine with fewer cores than ranks it needs --oversubscribe.
  set(HALFCAR_MPI_TEST_ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  set(HALFCAR_MPIEXEC_FLAGS "")
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE mpiexec_version
                  ERROR_QUIET)
  if(mpiexec_version MATCHES "Open MPI|OpenRTE")
    set(HALFCAR_MPIEXEC_FLAGS --oversubscribe)
  endif()
  # Under the sanitizers Open MPI's ranks end with its own allocations still held, many by
  # components it has unloaded by then, whose frames no suppression can name: the leak check
  # is off in those processes (the same code is leak-checked in the tests without MPI), every
  # other AddressSanitizer and UBSan check stays on.
  set(HALFCAR_MPI_SANITIZE_PROPERTIES "")
  if(HALFCAR_SANITIZE)
    set(HALFCAR_MPI_SANITIZE_PROPERTIES ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
endif()

foreach(module base numerics model linearization control response solver road simulation
               optimization fitting spec report study distributed cli layers install schema
               memcheck docs style reference)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(HALFCAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
