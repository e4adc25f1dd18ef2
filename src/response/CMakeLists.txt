target_sources(halfcar_lib PRIVATE spectral_step_response.cc step_response_checks.cc half_car_response.cc)
# Complex division without C99 inf/nan recovery (all operands here are finite): __divdc3 was
# a measurable share of the modal response.
set_source_files_properties(spectral_step_response.cc TARGET_DIRECTORY halfcar_lib
                            PROPERTIES COMPILE_OPTIONS -fcx-fortran-rules)
