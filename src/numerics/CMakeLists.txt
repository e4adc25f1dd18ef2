target_sources(halfcar_lib PRIVATE anderson.cc modal_decomposition.cc)
