#pragma once
// The work a study hands to a TaskExecutor, computed by the same function on every rank:
// the evaluation of a design and the Monte Carlo simulation of one figure point. Both are
// pure functions of their input, so they may run anywhere. Every rank builds the function
// from the same study (StudyDesigns), so an evaluation's task carries only the design's
// values, and its outcome only the output values: binary, doubles as in memory (the ranks of
// a job run one build on one kind of machine).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "base/task_executor.h"
#include "model/design_parameter.h"
#include "simulation/monte_carlo_options.h"
#include "study/study_designs.h"

namespace halfcar {

namespace study_task {
// input: EncodeDesignValues; output: EncodeEvaluationValues of its evaluation (with the
// derivatives along the input's parameters, if any). A design that cannot be evaluated is a
// failed outcome with the reason a study records ("invalid design: ...", the solver's
// message, "evaluation error: ...").
constexpr int kEvaluate = 1;
// input: the design document (JSON text), with {"monte_carlo": {"actuator": ...}} where the
// point's actuator law is not the study's; output: the Monte Carlo point document
// (MonteCarloPointToJson, JSON text). Failure kInput for an invalid design, kSolver for a
// diverged realization or fixed point.
constexpr int kSimulate = 2;
// input: the design document (JSON text) with the simulation's settings as its "monte_carlo"
// block (every key the block of a spec takes); output: the verification point document
// (VerificationPointToJson, JSON text). Failures as kSimulate's.
constexpr int kVerify = 3;
}  // namespace study_task

// The simulation settings of a Monte Carlo point: `options` with the actuator law of the
// point's design document (its "monte_carlo" block), if it names one.
MonteCarloOptions WithPointSettings(MonteCarloOptions options, const nlohmann::json& design);

// A design of the study by its values, and the fields to differentiate along (none: no
// derivatives).
struct DesignValues {
  std::vector<double> fixed, values;
  std::vector<DesignParameter> gradient;
  // The outputs (JSON Pointers) whose derivatives are wanted; empty: every differentiable
  // one (EvaluateDesign's gradient_outputs).
  std::vector<std::string> gradient_outputs;
  // A multi-scenario study's scenario (StudyDesigns::InScenario) whose design this is; -1: the
  // study's own design.
  int scenario = -1;
};
std::string EncodeDesignValues(const DesignValues& design);
std::optional<DesignValues> DecodeDesignValues(std::string_view bytes);

// An evaluation's output values: what a rank sends back and the evaluation store keeps.
struct EvaluationValues {
  std::uint64_t layout = 0;   // OutputLayout::id() of the values' order
  std::vector<double> values;
  Eigen::MatrixXd gradient;   // the layout's differentiable outputs x the parameters
};
std::string EncodeEvaluationValues(const EvaluationValues& evaluation);
// nullopt for bytes that are not such a record.
std::optional<EvaluationValues> DecodeEvaluationValues(std::string_view bytes);

// `designs` resolves an evaluation's values into its design; `monte_carlo` are the
// simulations' settings, its `threads` the most realization threads of one point (a Monte
// Carlo task uses no more than the executor gives it).
TaskFunction MakeStudyTaskFunction(std::shared_ptr<const StudyDesigns> designs,
                                   MonteCarloOptions monte_carlo);

}  // namespace halfcar
