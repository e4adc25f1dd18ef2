#pragma once
// Designs shared by the simulation tests.
#include <string>

#include "io/json_reader.h"
#include "study/design_spec.h"

namespace halfcar::testing {

inline nlohmann::json SeedSpec() {
  return io::ReadJsonFile(std::string(HALFCAR_SOURCE_DIR) + "/studies/seed_vehicle.json");
}

// The seed vehicle with the given preview distance (and optionally linear springs).
inline Design SeedDesign(double preview_distance = 2.0, double alpha = -1) {
  nlohmann::json spec = SeedSpec();
  spec["control"]["preview_distance"] = preview_distance;
  if (alpha >= 0) {
    spec["vehicle"]["front"]["alpha"] = alpha;
    spec["vehicle"]["rear"]["alpha"] = alpha;
  }
  return ParseDesignSpec(spec, HALFCAR_SOURCE_DIR);
}

}  // namespace halfcar::testing
