# The statistical-linearization fixed point: the inner solver every study calls.
halfcar_add_module(solver
  SOURCES statistical_linearization.cc sensitivity.cc output_table.cc design_evaluation.cc
          plausibility.cc
  DEPENDS response)
