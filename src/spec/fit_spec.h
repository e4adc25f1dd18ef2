#pragma once
// FIT.json: which loops to fit and how (docs/fitting.md has the full description).
//   {"loops": [{"file": "loop1.csv", "time": "t", "displacement": "x", "force": "F"}],
//    "fixed": {"A": 1.0}, "initial": {"stiffness": 20000}, "bounds": {"n": [1, 4]},
//    "loss": {"type": "huber", "scale": 20}, "starts": 2, "max_iterations": 200}
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fitting/fit_options.h"
#include "fitting/loop_data.h"

namespace halfcar {

struct LoopSource {
  std::string file;      // as written in the spec
  std::string path;      // resolved against the spec's directory
  LoopColumns columns;
};

struct FitSpec {
  std::vector<LoopSource> loops;
  FitOptions options;
};

// Validates `spec`; errors name the JSON path. `base_dir` resolves relative loop files.
FitSpec ParseFitSpec(const nlohmann::json& spec, const std::string& base_dir);

// Reads every loop file of `spec` (errors name file, line and column).
std::vector<LoopData> ReadLoops(const FitSpec& spec);

}  // namespace halfcar
