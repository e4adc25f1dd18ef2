# The Python package `halfcar`: halfcar/*.py and the extension halfcar/_core, assembled in
# <build>/python/halfcar so that PYTHONPATH=<build>/python imports it from the build tree.
# `cmake --install` puts the same package into HALFCAR_PYTHON_INSTALL_DIR (component python).
pybind11_add_module(halfcar_python MODULE NO_EXTRAS halfcar_core.cc)
target_link_libraries(halfcar_python PRIVATE halfcar_study)
halfcar_set_warnings(halfcar_python)
set(HALFCAR_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/halfcar)
set_target_properties(halfcar_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${HALFCAR_PYTHON_PACKAGE_DIR})

set(sources __init__.py _errors.py)
set(copies "")
foreach(file IN LISTS sources)
  add_custom_command(OUTPUT ${HALFCAR_PYTHON_PACKAGE_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/halfcar/${file}
            ${HALFCAR_PYTHON_PACKAGE_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/halfcar/${file})
  list(APPEND copies ${HALFCAR_PYTHON_PACKAGE_DIR}/${file})
endforeach()
add_custom_target(halfcar_python_files ALL DEPENDS ${copies})
add_dependencies(halfcar_python halfcar_python_files)

# Where `cmake --install` puts the package, relative to the prefix unless absolute: the
# interpreter's own directory for packages under a local prefix, which is on its sys.path for
# the default prefix /usr/local (Debian: lib/python3.11/dist-packages).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c [=[
import sys, sysconfig
scheme = "posix_local" if "posix_local" in sysconfig.get_scheme_names() else "posix_prefix"
path = sysconfig.get_path("platlib", scheme, {"platbase": "@", "base": "@"})
path = path.replace("@/local/", "@/", 1) if scheme == "posix_local" else path
print(path[2:], end="")
]=]
  OUTPUT_VARIABLE _halfcar_python_dir RESULT_VARIABLE _halfcar_python_status)
if(NOT _halfcar_python_status EQUAL 0 OR _halfcar_python_dir STREQUAL "")
  set(_halfcar_python_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(HALFCAR_PYTHON_INSTALL_DIR ${_halfcar_python_dir} CACHE STRING
    "Directory (relative to the install prefix, or absolute) that receives the package halfcar/")
install(TARGETS halfcar_python LIBRARY DESTINATION ${HALFCAR_PYTHON_INSTALL_DIR}/halfcar
        COMPONENT python)
list(TRANSFORM sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/halfcar/)
install(FILES ${sources} DESTINATION ${HALFCAR_PYTHON_INSTALL_DIR}/halfcar COMPONENT python)
# The plugins (SLICOT, NSGA-II, Ipopt, the fit) next to the extension, where an installed package
# looks for them first.
install(TARGETS halfcar_slicot halfcar_nsga2 halfcar_ipopt halfcar_ceres_fit LIBRARY DESTINATION ${HALFCAR_PYTHON_INSTALL_DIR}/halfcar
        COMPONENT python)
# The report pages' charting library, where the installed package looks for it first (report/).
install(DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/halfcar/report/
        DESTINATION ${HALFCAR_PYTHON_INSTALL_DIR}/halfcar/report COMPONENT python OPTIONAL)
