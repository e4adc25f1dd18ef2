#include "study/study_tasks.h"

#include <chrono>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "report/evaluation_report.h"
#include "report/simulation_report.h"
#include "simulation/design_simulation.h"
#include "solver/sensitivity.h"
#include "spec/design_pointer.h"
#include "spec/design_spec.h"

namespace halfcar {

namespace {

const nlohmann::json& DesignOf(const Task& task, nlohmann::json& parsed) {
  if (const auto* local = std::any_cast<nlohmann::json>(&task.local)) return *local;
  parsed = nlohmann::json::parse(task.input);
  return parsed;
}

// The parameters of a kEvaluateGradient task.
std::vector<DesignParameter> GradientOf(const nlohmann::json& pointers) {
  std::vector<DesignParameter> parameters;
  for (const nlohmann::json& pointer : pointers) {
    const std::optional<DesignParameter> p = DesignParameterAt(pointer.get<std::string>());
    if (!p) throw InputError(pointer.get<std::string>() + " is not a continuous design field");
    parameters.push_back(*p);
  }
  return parameters;
}

// `gradient` null: no derivatives; else the pointers of the fields to differentiate along.
TaskOutcome Evaluate(const std::string& base_dir, const nlohmann::json& design,
                     const nlohmann::json* gradient) {
  TaskOutcome o;
  const auto start = std::chrono::steady_clock::now();
  try {
    const DesignSpec d = ParseDesignSpec(design, base_dir);
    const EquivalentLinearSolution e = SolveEquivalentLinearization(d.design, d.linearization);
    nlohmann::json output;
    if (gradient) {
      const DesignSensitivity s = ComputeDesignSensitivity(d.design, e, GradientOf(*gradient));
      output = EvaluationToJson(d.design, d.linearization, e, nullptr, &s);
    } else {
      output = EvaluationToJson(d.design, d.linearization, e, nullptr);
    }
    output.erase("spec");
    o.output = output.dump();
    o.local = std::move(output);
  } catch (const InputError& e) {
    o.failure = TaskFailure::kInput;
    o.reason = std::string("invalid design: ") + e.what();
  } catch (const SolverError& e) {
    o.failure = TaskFailure::kSolver;
    o.reason = e.what();
  } catch (const std::exception& e) {
    o.failure = TaskFailure::kOther;
    o.reason = std::string("evaluation error: ") + e.what();
  }
  o.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

// On at most `threads` threads (what the executor gives the task; the realizations' numbers do
// not depend on it).
TaskOutcome Simulate(const std::string& base_dir, MonteCarloOptions options,
                     const nlohmann::json& design_json, int threads) {
  if (threads > 0 && (options.threads <= 0 || options.threads > threads)) options.threads = threads;
  TaskOutcome o;
  try {
    const DesignSpec design = ParseDesignSpec(design_json, base_dir);
    const DesignSimulation s = SimulateDesign(design.design, design.linearization, options);
    const RmsStatistics& statistics = s.monte_carlo.statistics;
    nlohmann::json result = {{"rms", OutputTreeToJson(statistics.rms)},
                             {"rms_stderr", OutputTreeToJson(statistics.standard_error)},
                             {"equivalent_linear", RmsToJson(s.linear.response)},
                             {"band_limited_linear", RmsToJson(s.band_limited)},
                             {"realizations", statistics.realizations},
                             {"wall_time", s.monte_carlo.wall_time}};
    o.output = result.dump();
    o.wall_time = s.monte_carlo.wall_time;
    o.local = std::move(result);
  } catch (const InputError& e) {
    o.failure = TaskFailure::kInput;
    o.reason = e.what();
  } catch (const SolverError& e) {
    o.failure = TaskFailure::kSolver;
    o.reason = e.what();
  }
  return o;
}

}  // namespace

TaskFunction MakeStudyTaskFunction(std::string base_dir, MonteCarloOptions monte_carlo) {
  return [base_dir = std::move(base_dir), monte_carlo](const Task& task, int threads) {
    nlohmann::json parsed;
    const nlohmann::json& design = DesignOf(task, parsed);
    if (task.kind == study_task::kSimulate) return Simulate(base_dir, monte_carlo, design, threads);
    if (task.kind == study_task::kEvaluateGradient) {
      return Evaluate(base_dir, design.at("design"), &design.at("gradient"));
    }
    return Evaluate(base_dir, design, nullptr);
  };
}

}  // namespace halfcar
