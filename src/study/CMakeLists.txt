target_sources(halfcar_lib PRIVATE design_spec.cc evaluate.cc)
target_sources(halfcar_lib PRIVATE
  json_pointer_design.cc evaluation_store.cc study_spec.cc design_evaluator.cc progress.cc
  sweep.cc csv_table.cc plots.cc monte_carlo_figures.cc study_runner.cc)
target_link_libraries(halfcar_lib PUBLIC SQLite::SQLite3)
