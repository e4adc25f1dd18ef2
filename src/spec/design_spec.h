#pragma once
// Reading a design (model/design.h) and the fixed point's settings from the `vehicle`, `road`,
// `control` and optional `linearization` blocks of a spec. The JSON schema is
// docs/spec.schema.json; field meanings, units and ranges are in docs/spec.md.
#include <string>

#include <nlohmann/json.hpp>

#include "model/design.h"
#include "solver/statistical_linearization.h"
#include "spec/json_reader.h"

namespace halfcar {

// What `evaluate` reads from a spec: the design and the fixed point's settings.
struct DesignSpec {
  Design design;
  LinearizationOptions linearization;
};

// Reads the design blocks from `root` (a spec's top-level object). Other top-level blocks
// are left for the caller, who calls root.Finish() when it has read them all. `base_dir` is
// the directory relative file references in the spec are resolved against.
DesignSpec ReadDesignSpec(ObjectReader& root, const std::string& base_dir);

// Parses a whole `evaluate` spec (design blocks only; unknown top-level keys are errors
// except the ones named in `also_allowed`, which are skipped).
DesignSpec ParseDesignSpec(const nlohmann::json& spec, const std::string& base_dir,
                       const std::vector<std::string>& also_allowed = {});

}  // namespace halfcar
