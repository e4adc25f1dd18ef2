# JSON specs (design, Monte Carlo, study, fit) read and validated into the plain structs.
halfcar_add_module(spec
  SOURCES json_reader.cc json_pointer.cc design_spec.cc design_pointer.cc monte_carlo_spec.cc
          study_spec.cc fit_spec.cc spec_document.cc scenario_metric.cc
  DEPENDS simulation optimization fitting
  LIBRARIES nlohmann_json::nlohmann_json)
