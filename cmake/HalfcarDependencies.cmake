# Third-party libraries, all from Debian packages (scripts/setup.sh). Found once here so
# that their imported targets are visible everywhere; each is linked only by the module
# that uses it (src/<module>/CMakeLists.txt), which tests/layers checks.

# halfcar_optional_component(<name> <found> <what installs it>): a component whose absence
# leaves tests out (and features off). With HALFCAR_REQUIRE_ALL=ON, as CI configures, a missing
# one fails the configuration, naming it, so that no test is ever dropped silently.
function(halfcar_optional_component name found install)
  if(found)
    message(STATUS "component ${name}: found")
  elseif(HALFCAR_REQUIRE_ALL)
    message(FATAL_ERROR "HALFCAR_REQUIRE_ALL: component missing: ${name}; its tests would be "
                        "left out (${install})")
  else()
    message(STATUS "component ${name}: missing, its tests are left out (${install})")
  endif()
endfunction()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(LAPACK REQUIRED)
find_package(BLAS REQUIRED)
find_package(SLICOT REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(Pagmo REQUIRED)
find_package(SQLite3 REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET GLOBAL fftw3)
# xxHash, header only (XXH_INLINE_ALL in the study sources that hash): nothing to link or load.
find_path(XXHASH_INCLUDE_DIR xxhash.h)
if(NOT XXHASH_INCLUDE_DIR)
  message(FATAL_ERROR "xxhash.h not found (scripts/setup.sh installs it: libxxhash-dev)")
endif()

# MPI is optional (docs/parallel.md): found, it is used unless HALFCAR_WITH_MPI=OFF; without it
# halfcar builds and runs as one process.
find_package(MPI COMPONENTS CXX QUIET)
option(HALFCAR_WITH_MPI "Spread `halfcar run` and `halfcar simulate` over the ranks of an MPI job"
       ${MPI_CXX_FOUND})
halfcar_optional_component(MPI "${MPI_CXX_FOUND}"
                           "scripts/setup.sh installs Open MPI: libopenmpi-dev, openmpi-bin")
if(HALFCAR_REQUIRE_ALL AND NOT HALFCAR_WITH_MPI)
  message(FATAL_ERROR "HALFCAR_REQUIRE_ALL: HALFCAR_WITH_MPI is OFF, which leaves the MPI tests out")
endif()
if(HALFCAR_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "HALFCAR_WITH_MPI is ON but no MPI was found (scripts/setup.sh installs "
                      "Open MPI: libopenmpi-dev, openmpi-bin)")
endif()

# gnuplot draws the figures at run time (report/); without it the figure tests skip.
find_program(HALFCAR_GNUPLOT gnuplot)
halfcar_optional_component(gnuplot "${HALFCAR_GNUPLOT}" "scripts/setup.sh installs gnuplot-nox")
