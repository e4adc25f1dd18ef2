# The sanitizer build (HALFCAR_SANITIZE=ON): AddressSanitizer (with LeakSanitizer) and
# UndefinedBehaviorSanitizer on every target, what its tests need to run under them, and the
# check that Eigen allocates in it as Debian's libceres does (docs/architecture.md,
# "Sanitizers").
if(NOT HALFCAR_SANITIZE)
  return()
endif()

add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)

# Disk: each test executable takes in most of the instrumented libraries, whose UBSan check
# data and line tables a position-independent executable doubles with relocations. Linked
# without PIE and with compressed debug sections (which the sanitizers' symbolizer reads), a
# test is half the size (70 MB rather than 140 MB), and the whole sanitizer build fits in less
# than half the disk.
add_compile_options(-gz)
add_link_options(-gz $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)

# Eigen takes a dynamic matrix's memory from plain malloc where malloc already aligns to its 16
# bytes (glibc, 64 bits), except when compiled with AddressSanitizer: there it allocates 16
# bytes more and returns an offset pointer (Eigen/src/Core/util/Memory.h tests
# __SANITIZE_ADDRESS__). The fit plugin links Debian's static libceres.a, compiled without the
# sanitizer, and the linker keeps one copy of each of Eigen's inline functions for both: Ceres's
# covariance resized a matrix with our copy and freed it with its own inlined free ("attempting
# free on address which was not malloc()-ed"). AddressSanitizer's malloc aligns to 16 bytes as
# glibc's does (Eigen asserts it on every allocation in this build), so plain malloc is right
# here too and both sides agree; src/plugins/ceres_fit/tools/eigen_agreement_check.cc checks it
# at build time.
add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)

# The runtime an interpreter not built with the sanitizer must preload to load the sanitized
# Python extension (tests/python).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(_halfcar_asan_runtime libasan.so)
else()
  set(_halfcar_asan_runtime libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
endif()
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_halfcar_asan_runtime}
                OUTPUT_VARIABLE HALFCAR_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
get_filename_component(HALFCAR_ASAN_RUNTIME "${HALFCAR_ASAN_RUNTIME}" REALPATH)
if(NOT EXISTS "${HALFCAR_ASAN_RUNTIME}" OR IS_DIRECTORY "${HALFCAR_ASAN_RUNTIME}")
  message(FATAL_ERROR "HALFCAR_SANITIZE: ${CMAKE_CXX_COMPILER} does not know its AddressSanitizer "
                      "runtime ${_halfcar_asan_runtime}")
endif()

# The C++ runtime, which such an interpreter must preload after the sanitizer's: the runtime's
# interceptor of __cxa_throw looks the real one up when it starts, in the libraries loaded
# then, and an interpreter without libstdc++ would leave it none (every C++ exception would
# then abort the process).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE HALFCAR_CXX_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(HALFCAR_CXX_RUNTIME "${HALFCAR_CXX_RUNTIME}" REALPATH)
  if(NOT EXISTS "${HALFCAR_CXX_RUNTIME}" OR IS_DIRECTORY "${HALFCAR_CXX_RUNTIME}")
    message(FATAL_ERROR "HALFCAR_SANITIZE: ${CMAKE_CXX_COMPILER} does not know its libstdc++.so")
  endif()
  set(HALFCAR_PRELOAD "${HALFCAR_ASAN_RUNTIME}:${HALFCAR_CXX_RUNTIME}")
else()
  set(HALFCAR_PRELOAD "${HALFCAR_ASAN_RUNTIME}")
endif()
