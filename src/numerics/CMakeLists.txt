target_sources(halfcar_lib PRIVATE anderson.cc modal_decomposition.cc)
# Complex division without C99 inf/nan recovery (operands are finite eigenvalue sums).
set_source_files_properties(modal_decomposition.cc TARGET_DIRECTORY halfcar_lib
                            PROPERTIES COMPILE_OPTIONS -fcx-fortran-rules)
