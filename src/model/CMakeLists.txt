# The half car: parameters, Bouc–Wen law, state-space models, the plain Design structs.
halfcar_add_module(model
  SOURCES bouc_wen.cc half_car_model.cc control_parameters.cc design_parameter.cc
          iso8608_road_class.cc
  DEPENDS numerics
  LIBRARIES Eigen3::Eigen)
