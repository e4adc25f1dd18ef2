# FindSLICOT: the SLICOT control library (Debian libslicot-dev), as the imported target
# SLICOT::SLICOT. SLICOT is Fortran 77 calling LAPACK and BLAS: the shared library records
# its Fortran runtime itself; a static one gets the runtime CMake's Fortran compiler reports.
include(FindPackageHandleStandardArgs)
find_library(SLICOT_LIBRARY NAMES slicot)
find_package_handle_standard_args(SLICOT REQUIRED_VARS SLICOT_LIBRARY)
if(SLICOT_FOUND AND NOT TARGET SLICOT::SLICOT)
  if(NOT TARGET LAPACK::LAPACK)
    find_package(LAPACK REQUIRED)
  endif()
  if(SLICOT_LIBRARY MATCHES "\\.a$")
    add_library(SLICOT::SLICOT STATIC IMPORTED)
    include(CheckLanguage)
    check_language(Fortran)
    if(NOT CMAKE_Fortran_COMPILER)
      message(FATAL_ERROR "static SLICOT (${SLICOT_LIBRARY}) needs a Fortran compiler for its runtime")
    endif()
    enable_language(Fortran)
    set(_slicot_runtime ${CMAKE_Fortran_IMPLICIT_LINK_LIBRARIES})
    list(REMOVE_ITEM _slicot_runtime c m pthread)
  else()
    add_library(SLICOT::SLICOT SHARED IMPORTED)
    set(_slicot_runtime "")
  endif()
  set_target_properties(SLICOT::SLICOT PROPERTIES
    IMPORTED_LOCATION "${SLICOT_LIBRARY}"
    INTERFACE_LINK_LIBRARIES "LAPACK::LAPACK;BLAS::BLAS;${_slicot_runtime}")
endif()
mark_as_advanced(SLICOT_LIBRARY)
