#pragma once
// A design: the vehicle, the road it runs on and its controller, in plain SI structs. The spec
// layer (spec/design_spec.h) reads one from the `vehicle`, `road` and `control` blocks of a
// JSON spec; everything below it takes a Design and never sees JSON.
#include "model/control_parameters.h"
#include "model/road_parameters.h"
#include "model/vehicle.h"

namespace halfcar {

struct Design {
  VehicleParameters vehicle;
  RoadParameters road;
  ControlParameters control;
};

}  // namespace halfcar
