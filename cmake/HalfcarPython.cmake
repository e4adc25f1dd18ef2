# The Python module (python/): Debian's interpreter /usr/bin/python3, whose NumPy, pandas,
# SciPy, pytest and dask are Debian packages (scripts/setup.sh), and pybind11 from
# pybind11-dev. HALFCAR_BUILD_PYTHON defaults to ON when both are found, except in the
# sanitizer build: an extension built with ASan loads only into an interpreter that preloads
# libasan, so that build leaves the module (and its tests) out.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # A python3 earlier on PATH (pyenv, a virtualenv) lacks Debian's packages.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "Python interpreter of the Python module and of the script tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(_halfcar_python_default OFF)
if(Python3_Development.Module_FOUND AND NOT HALFCAR_SANITIZE)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(_halfcar_python_default ON)
  endif()
endif()
option(HALFCAR_BUILD_PYTHON "Build the Python module `halfcar` (python/)" ${_halfcar_python_default})
if(HALFCAR_BUILD_PYTHON AND NOT pybind11_FOUND)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()
