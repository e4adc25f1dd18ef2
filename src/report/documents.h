#pragma once
// From a spec document to its result document, as `halfcar evaluate`, `simulate` and `fit`
// make it: one definition for the CLI and the Python module. `base_dir` is the directory that
// relative file references of the spec (`from_fit`, loop files) resolve against: the spec
// file's directory, or "" for the current one. Bad input throws InputError naming the JSON
// path; a numerical failure throws SolverError.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fitting/loop_data.h"
#include "report/gnuplot.h"
#include "simulation/design_simulation.h"
#include "spec/design_spec.h"

namespace halfcar {

// The `evaluate` document (report/evaluation_report.h) of a design spec. The spec may carry a
// `monte_carlo` block and a `name` (they belong to other commands and are not read). The
// document's `spec` is the spec with its fitted springs inline (InlineFittedSprings).
// `gradient`: JSON Pointers of spec fields (or "all", spec/design_pointer.h) whose exact
// derivatives the document gains as its "gradient" block; a pointer that names no such field
// throws InputError "<gradient_option>: ..." whose pointer() is that pointer.
// `gradient_of`: the outputs (JSON Pointers) the block gives, all differentiable ones if
// empty; one that is no differentiable output of the design, or any without `gradient`,
// throws GradientPointerError "<gradient_of_option>: ...".
nlohmann::json EvaluateDocument(const nlohmann::json& spec, const std::string& base_dir,
                                const std::vector<std::string>& gradient = {},
                                const std::string& gradient_option = "gradient",
                                const std::vector<std::string>& gradient_of = {},
                                const std::string& gradient_of_option = "gradient_of");

// What `simulate` reads from a spec: the design blocks, the optional `monte_carlo` block and
// an optional `name`.
struct SimulationSpec {
  DesignSpec design;
  MonteCarloOptions monte_carlo;
  std::string base_dir;  // what the spec's relative files resolve against
};
SimulationSpec ReadSimulationSpec(const nlohmann::json& spec, const std::string& base_dir);

struct SimulationRun {
  nlohmann::json document;                 // the `simulate` document
  std::optional<FirstRealization> first;   // realization 0's histories, when asked for
};

// The `simulate` document of `parsed`, read from `spec` (echoed in the document, its fitted
// springs inline).
// `histories`: keep realization 0's time histories in SimulationRun::first.
SimulationRun SimulateDocument(const SimulationSpec& parsed, const nlohmann::json& spec,
                               bool histories,
                               const MonteCarloProgressCallback& progress = nullptr);

// Whether, where and how `fit` draws its loop plots: <dir>/<stem>_loop<i>.svg (or .png; dir ""
// is the current directory), named in the document relative to `relative_to` ("" the current
// directory), or as written when that is unset.
struct FitPlotOptions {
  bool draw = false;
  std::string dir;
  std::string stem = "fit";
  FigureFormat format = FigureFormat::kSvg;
  std::optional<std::string> relative_to;
};

struct FitRun {
  nlohmann::json document;             // the fit result document (report/fit_report.h)
  std::vector<std::string> warnings;   // the fit's warnings, then the plots' (also in document)
  std::vector<LoopData> loops;         // the loops fitted, and the fitted force at their
  std::vector<std::vector<double>> model_force;  // samples (for the fit's report page)
};

FitRun FitDocument(const nlohmann::json& spec, const std::string& base_dir,
                   const FitPlotOptions& plots);

}  // namespace halfcar
