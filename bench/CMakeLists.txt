find_package(benchmark REQUIRED)

function(halfcar_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE halfcar_study benchmark::benchmark ${ARGN})
  halfcar_set_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  halfcar_add_benchmark(${name})
endforeach()

# Not a benchmark: the reliability campaign's runner (docs/method.md §11).
add_executable(design_campaign design_campaign.cc)
target_link_libraries(design_campaign PRIVATE halfcar_study)
halfcar_set_warnings(design_campaign)
target_include_directories(design_campaign PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(design_campaign PRIVATE HALFCAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Not a benchmark: the validity campaign of the equivalent linearization against Monte Carlo
# (docs/method.md §12; bench/validity_campaign_analysis.py reads its CSV).
add_executable(validity_campaign validity_campaign.cc)
target_link_libraries(validity_campaign PRIVATE halfcar_study)
halfcar_set_warnings(validity_campaign)
target_include_directories(validity_campaign PRIVATE ${PROJECT_SOURCE_DIR}/tests)
