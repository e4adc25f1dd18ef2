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

// The spec with every axle's `from_fit` replaced by the values read from the fit result (the
// keys given next to from_fit keep their values, as the reader lets them override the fit's)
// and by `fitted_from`: {"file": the fit result's absolute path, "sha256": its checksum}, the
// provenance, which the reader accepts and does not read. The result reads as the same design
// anywhere, without the fit file. Anything else is kept as written; a spec without from_fit
// is returned as it is. Throws the reader's InputError for a fit file that cannot be read.
nlohmann::json InlineFittedSprings(const nlohmann::json& spec, const std::string& base_dir);

}  // namespace halfcar
