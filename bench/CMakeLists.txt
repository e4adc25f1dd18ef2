find_package(benchmark REQUIRED)

function(halfcar_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE halfcar_lib benchmark::benchmark ${ARGN})
  target_compile_definitions(${name} PRIVATE HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  halfcar_add_benchmark(${name})
endforeach()
