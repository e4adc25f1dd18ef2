# Dense linear algebra on small matrices: Anderson mixing, modal decomposition and Lyapunov.
halfcar_add_module(numerics
  SOURCES anderson.cc complex_product.cc lanes.cc linear_filter.cc modal_decomposition.cc
          modal_sensitivity.cc
  DEPENDS base
  LIBRARIES Eigen3::Eigen)
halfcar_fast_complex_division(modal_decomposition.cc)
