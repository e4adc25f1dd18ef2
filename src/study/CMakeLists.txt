# Design studies: sweeps, optimization, Pareto fronts, the resumable evaluation store, the
# study's report.
halfcar_add_module(study
  SOURCES study_designs.cc evaluation_store.cc output_lock.cc study_tasks.cc design_numbering.cc design_evaluator.cc progress.cc sweep.cc
          study_problem.cc monte_carlo_points.cc sweep_study.cc optimize_study.cc pareto_study.cc
          verification.cc correction.cc study_writer.cc study_runner.cc
          base_design.cc study_folder.cc study_charts.cc study_report.cc
  DEPENDS report
  LIBRARIES SQLite::SQLite3)
target_include_directories(halfcar_study SYSTEM PRIVATE ${XXHASH_INCLUDE_DIR})
