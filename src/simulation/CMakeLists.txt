target_sources(halfcar_lib PRIVATE
  preview_feedforward.cc monte_carlo_spec.cc half_car_simulation.cc rms_statistics.cc
  band_limited_response.cc monte_carlo.cc simulation_report.cc)
