# Gaussian equivalent coefficients of the Bouc–Wen law.
halfcar_add_module(linearization
  SOURCES gaussian_bouc_wen.cc
  DEPENDS model
  LIBRARIES Boost::headers)
