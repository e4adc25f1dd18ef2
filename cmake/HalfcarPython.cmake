# The Python module (python/): Debian's interpreter /usr/bin/python3, whose NumPy, pandas,
# SciPy, pytest and dask are Debian packages (scripts/setup.sh), and pybind11 from
# pybind11-dev. HALFCAR_BUILD_PYTHON defaults to ON when both are found. In the sanitizer build
# the extension is built with the sanitizers too and its tests run under an interpreter that
# preloads the sanitizer runtime (tests/python/CMakeLists.txt).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # A python3 earlier on PATH (pyenv, a virtualenv) lacks Debian's packages.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "Python interpreter of the Python module and of the script tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(_halfcar_python_default OFF)
if(Python3_Development.Module_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(_halfcar_python_default ON)
  endif()
endif()
halfcar_optional_component("Python module (python3-dev, pybind11)" "${_halfcar_python_default}"
                           "scripts/setup.sh installs python3-dev, pybind11-dev")
option(HALFCAR_BUILD_PYTHON "Build the Python module `halfcar` (python/)" ${_halfcar_python_default})
if(HALFCAR_REQUIRE_ALL AND NOT HALFCAR_BUILD_PYTHON)
  message(FATAL_ERROR "HALFCAR_REQUIRE_ALL: HALFCAR_BUILD_PYTHON is OFF, which leaves the Python "
                      "tests out")
endif()
if(HALFCAR_BUILD_PYTHON AND NOT pybind11_FOUND)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()
