# Monte Carlo check: the nonlinear half car in time on random roads, pooled statistics.
halfcar_add_module(simulation
  SOURCES preview_feedforward.cc half_car_simulation.cc rms_statistics.cc
          band_limited_response.cc monte_carlo_options.cc monte_carlo.cc design_simulation.cc
          ride_statistics.cc simulated_outputs.cc
  DEPENDS solver road
  LIBRARIES Threads::Threads)
halfcar_exact_lanes(half_car_simulation.cc ride_statistics.cc)
