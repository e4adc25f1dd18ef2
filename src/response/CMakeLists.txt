# Stationary random response of the preview-controlled linear half car.
halfcar_add_module(response
  SOURCES spectral_step_response.cc step_response_checks.cc step_response_tangent.cc
          half_car_response.cc filtered_response.cc iso2631_weighting.cc
          ride_metrics.cc
  DEPENDS control linearization)
halfcar_fast_complex_division(spectral_step_response.cc step_response_tangent.cc)
