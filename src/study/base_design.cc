#include "study/base_design.h"

#include <cmath>

#include "base/errors.h"
#include "report/evaluation_report.h"
#include "solver/design_evaluation.h"
#include "spec/json_pointer.h"

namespace halfcar {

nlohmann::json BaseDesignSummary(const StudySpec& spec, const StudyProblem& problem,
                                 const DesignEvaluator& evaluator) {
  const std::vector<double> start = FirstDesignValues(spec);
  std::vector<std::vector<double>> fixed_sets{{}};
  if (spec.for_each) {
    fixed_sets.clear();
    for (double v : spec.for_each->values) fixed_sets.push_back({v});
  }
  nlohmann::json designs = nlohmann::json::array();
  for (const std::vector<double>& fixed : fixed_sets) {
    nlohmann::json entry = nlohmann::json::object();
    if (spec.for_each) entry["fixed"] = {{spec.for_each->path, fixed[0]}};
    nlohmann::json values = nlohmann::json::object();
    for (size_t i = 0; i < spec.variables.size(); ++i) values[spec.variables[i].path] = start[i];
    entry["values"] = values;
    try {
      const DesignSpec design = evaluator.designs().Read(fixed, start);
      const DesignEvaluation e = EvaluateDesign(design.design, design.linearization);
      nlohmann::json document = nlohmann::json::object();
      WriteOutputs(*e.layout, e.values, document);
      nlohmann::json metrics = nlohmann::json::object();
      for (const std::string& m : problem.metrics) {
        const auto v = ReadMetric(document, m);
        metrics[m] = v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json();
      }
      entry["ok"] = true;
      entry["metrics"] = metrics;
    } catch (const InputError& e) {
      entry["ok"] = false;
      entry["reason"] = e.what();
    } catch (const SolverError& e) {
      entry["ok"] = false;
      entry["reason"] = e.what();
    }
    designs.push_back(entry);
  }
  const std::string where = spec.kind == StudyKind::kSweep ? "the sweep's first point"
                            : spec.for_each ? "the variables' initial values, at each for_each value"
                                            : "the variables' initial values";
  return {{"description", "the study's design at " + where}, {"designs", designs}};
}

}  // namespace halfcar
