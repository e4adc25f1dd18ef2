# Random road realizations by the spectral representation, sampled fast; Welch PSD.
halfcar_add_module(road
  SOURCES spectral_series.cc road_profile.cc psd_estimate.cc
  DEPENDS model
  LIBRARIES PkgConfig::FFTW3)
halfcar_exact_lanes(spectral_series.cc)
