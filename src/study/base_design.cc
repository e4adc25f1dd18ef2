#include "study/base_design.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "report/evaluation_report.h"
#include "solver/design_evaluation.h"
#include "spec/json_pointer.h"
#include "spec/scenario_metric.h"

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
    const std::vector<std::string>& columns = evaluator.variable_paths();
    for (size_t i = 0; i < columns.size(); ++i) values[columns[i]] = start[i];
    entry["values"] = values;
    const StudyDesigns& designs_of = evaluator.designs();
    const int scenarios = designs_of.scenario_count();
    try {
      // Each output document: the design's, or each scenario's.
      std::vector<nlohmann::json> documents;
      for (int k = 0; k < std::max(scenarios, 1); ++k) {
        const int s = scenarios > 0 ? k : -1;
        const DesignSpec design = (s >= 0 ? designs_of.InScenario(s) : designs_of)
                                      .Read(fixed, designs_of.ScenarioValues(start, s));
        const DesignEvaluation e = EvaluateDesign(design.design, design.linearization);
        documents.emplace_back(nlohmann::json::object());
        WriteOutputs(*e.layout, e.values, documents.back());
      }
      const auto value_in = [&](int k, const std::string& output) {
        const auto v = ReadMetric(documents[static_cast<size_t>(k)], output);
        return v && std::isfinite(*v) ? *v : NAN;
      };
      nlohmann::json metrics = nlohmann::json::object();
      for (const std::string& m : problem.metrics) {
        double v = NAN;
        const std::string_view name = ScenarioOf(m);
        const std::string output(ScenarioOutput(m));
        if (scenarios == 0) {
          v = value_in(0, m);
        } else if (name == "max") {
          v = -INFINITY;
          for (int k = 0; k < scenarios; ++k) {
            const double x = value_in(k, output);
            v = std::isnan(x) || std::isnan(v) ? NAN : std::max(v, x);
          }
        } else if (name == "mean" || name == "weighted") {
          const std::vector<double> shares = designs_of.AggregateShares(
              name == "mean" ? ScenarioAggregate::kMean : ScenarioAggregate::kWeighted);
          v = 0;
          for (int k = 0; k < scenarios; ++k) v += shares[static_cast<size_t>(k)] * value_in(k, output);
        } else {
          for (int k = 0; k < scenarios; ++k) {
            if (designs_of.scenario(k).name == name) v = value_in(k, output);
          }
        }
        metrics[m] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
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
