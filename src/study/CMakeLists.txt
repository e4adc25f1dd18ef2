# Design studies: sweeps, optimization, Pareto fronts, the resumable evaluation store.
halfcar_add_module(study
  SOURCES evaluation_store.cc design_evaluator.cc progress.cc sweep.cc monte_carlo_figures.cc
          study_runner.cc
  DEPENDS report
  LIBRARIES SQLite::SQLite3)
