# The library, one module per folder, bottom to top (docs/architecture.md): each links only
# modules listed before it. Up to and including `solver` nothing links JSON, SQLite, CLI11,
# the optimizers or Ceres.
configure_file(base/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/base/version.h @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/base/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/halfcar/base)

# Complex division without C99 inf/nan recovery where all operands are finite (eigenvalue
# sums): __divdc3 was a measurable share of the modal response. Only where the compiler has it.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fcx-fortran-rules HALFCAR_HAVE_CX_FORTRAN_RULES)
function(halfcar_fast_complex_division)
  if(HALFCAR_HAVE_CX_FORTRAN_RULES)
    set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                                PROPERTIES COMPILE_OPTIONS -fcx-fortran-rules)
  endif()
endfunction()

# The SIMD lane kernels (numerics/lanes.h) promise the same bits on every instruction set and in
# every lane: no contraction of a * b + c into a fused multiply-add, even where the build flags
# (-march=native, other architectures) would allow one.
check_cxx_compiler_flag(-ffp-contract=off HALFCAR_HAVE_FP_CONTRACT_OFF)
function(halfcar_exact_lanes)
  if(HALFCAR_HAVE_FP_CONTRACT_OFF)
    set_property(SOURCE ${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} APPEND
                 PROPERTY COMPILE_OPTIONS -ffp-contract=off)
  endif()
endfunction()

# Each plugin follows the module whose interface it implements.
foreach(module base numerics model linearization control plugins/slicot response solver road
               simulation optimization plugins/nsga2 plugins/ipopt fitting plugins/ceres_fit
               spec report study distributed plugins/mpi cli)
  add_subdirectory(${module})
endforeach()
halfcar_write_layer_table()
