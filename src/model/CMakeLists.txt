target_sources(halfcar_lib PRIVATE bouc_wen.cc half_car_model.cc)
