cmake_minimum_required(VERSION 3.25)
project(halfcar VERSION 0.8.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HALFCAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HALFCAR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HALFCAR_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(HALFCAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HALFCAR_FUZZ "Build the fuzz/ targets as libFuzzer executables (clang only)" OFF)
option(HALFCAR_REQUIRE_ALL
       "Fail configuring when an optional component (MPI, pybind11, gnuplot, ...) is missing (CI)" OFF)

# Every shared library halfcar links is on the system's search path. CMake's build-tree
# RUNPATH (Open MPI's directory and an empty entry, which means the working directory) only
# made the loader try more places for each library, the working directory among them.
set(CMAKE_SKIP_BUILD_RPATH ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HalfcarDependencies)
include(HalfcarSanitize)
include(HalfcarPython)
include(HalfcarModule)

add_subdirectory(src)
if(HALFCAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(HALFCAR_BUILD_TESTS)
  enable_testing()
endif()
if(HALFCAR_BUILD_TESTS OR HALFCAR_FUZZ)
  add_subdirectory(fuzz)
endif()
if(HALFCAR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HALFCAR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(HalfcarPackage)
