#pragma once
// A design: vehicle, road and controller, as read from the `vehicle`, `road`, `control` and
// (optional) `linearization` blocks of a spec. The JSON schema is docs/spec.schema.json.
#include <string>

#include <nlohmann/json.hpp>

#include "io/json_reader.h"
#include "control/control_parameters.h"
#include "model/vehicle.h"
#include "road/road_parameters.h"

namespace halfcar {

// Settings of the statistical-linearization fixed point.
struct LinearizationOptions {
  enum class Method { kAnderson, kDamped };
  Method method = Method::kAnderson;  // Anderson mixing needs ~4x fewer iterations
  double tolerance = 1e-10;           // relative change of (C_f, K_f, C_r, K_r)
  int max_iterations = 200;
  double damping = 0.5;               // relaxation of the damped iteration, and of the
                                      // fallback step after a rejected Anderson proposal
  double anderson_mixing = 1.0;       // relaxation inside Anderson's update (1: undamped)
  int anderson_depth = 4;             // number of previous residuals Anderson mixes
};

struct Design {
  VehicleParameters vehicle;
  RoadParameters road;
  ControlParameters control;
  LinearizationOptions linearization;
};

// Reads the design blocks from `root` (a spec's top-level object). Other top-level blocks
// are left for the caller, who calls root.Finish() when it has read them all. `base_dir` is
// the directory relative file references in the spec are resolved against.
Design ReadDesign(io::ObjectReader& root, const std::string& base_dir);

// Parses a whole `evaluate` spec (design blocks only; unknown top-level keys are errors
// except the ones named in `also_allowed`, which are skipped).
Design ParseDesignSpec(const nlohmann::json& spec, const std::string& base_dir,
                       const std::vector<std::string>& also_allowed = {});

}  // namespace halfcar
