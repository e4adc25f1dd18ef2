#pragma once
// The paper's example vehicle (section 4), as shipped in studies/seed_vehicle.json: the one
// design fixture of the tests, read through the spec layer like any user's spec.
#include <string>

#include <nlohmann/json.hpp>

#include "spec/design_spec.h"
#include "spec/json_reader.h"

namespace halfcar::testing {

inline std::string SourceDir() { return HALFCAR_SOURCE_DIR; }
inline std::string StudiesDir() { return SourceDir() + "/studies"; }

// studies/seed_vehicle.json as a JSON document.
inline nlohmann::json SeedSpec() { return ReadJsonFile(StudiesDir() + "/seed_vehicle.json"); }

// The seed design, optionally with another preview distance [m] and, for alpha >= 0, that
// elastic share on both axles (alpha = 1: linear springs).
inline Design SeedDesign(double preview_distance = 2.0, double alpha = -1) {
  nlohmann::json spec = SeedSpec();
  spec["control"]["preview_distance"] = preview_distance;
  if (alpha >= 0) {
    spec["vehicle"]["front"]["alpha"] = alpha;
    spec["vehicle"]["rear"]["alpha"] = alpha;
  }
  return ParseDesignSpec(spec, SourceDir(), {"name"}).design;
}

}  // namespace halfcar::testing
