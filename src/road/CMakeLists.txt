target_sources(halfcar_lib PRIVATE spectral_series.cc road_profile.cc psd_estimate.cc)
