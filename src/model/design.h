#pragma once
// A design: the vehicle, the road it runs on, its controller and how its ride is assessed
// for health, in plain SI structs. The spec
// layer (spec/design_spec.h) reads one from the `vehicle`, `road` and `control` blocks of a
// JSON spec; everything below it takes a Design and never sees JSON.
#include "model/control_parameters.h"
#include "model/road_parameters.h"
#include "model/vehicle.h"

namespace halfcar {

// How the ride is assessed for health (ISO 2631-1 clause 7 and Annex B; EU Directive
// 2002/44/EC): the daily exposure time the vibration dose and the A(8) value are scaled to.
struct HealthParameters {
  double exposure_hours = 8;  // [h] in (0, 24]
};

struct Design {
  VehicleParameters vehicle;
  RoadParameters road;
  ControlParameters control;
  HealthParameters health;
};

}  // namespace halfcar
