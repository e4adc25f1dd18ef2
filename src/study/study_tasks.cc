#include "study/study_tasks.h"

#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "report/simulation_report.h"
#include "simulation/design_simulation.h"
#include "solver/design_evaluation.h"
#include "spec/design_spec.h"
#include "spec/monte_carlo_spec.h"

namespace halfcar {

namespace {

// Little helpers for the binary records: counts as uint32, doubles and ids as in memory.
class Writer {
 public:
  explicit Writer(size_t bytes) { out_.reserve(bytes); }
  template <typename T>
  void Put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void Put(const double* v, size_t n) {
    out_.append(reinterpret_cast<const char*>(v), n * sizeof(double));
  }
  void PutBytes(std::string_view bytes) { out_.append(bytes); }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T& v) {
    if (bytes_.size() < sizeof v) return false;
    std::memcpy(&v, bytes_.data(), sizeof v);
    bytes_.remove_prefix(sizeof v);
    return true;
  }
  bool Get(double* v, size_t n) {
    if (n > bytes_.size() / sizeof(double)) return false;
    if (n > 0) std::memcpy(v, bytes_.data(), n * sizeof(double));
    bytes_.remove_prefix(n * sizeof(double));
    return true;
  }
  bool GetBytes(std::string& out, size_t n) {
    if (n > bytes_.size()) return false;
    out.assign(bytes_.substr(0, n));
    bytes_.remove_prefix(n);
    return true;
  }
  bool done() const { return bytes_.empty(); }

 private:
  std::string_view bytes_;
};

constexpr std::uint32_t kDesignMagic = 0x32564448;      // "HDV2"
constexpr std::uint32_t kEvaluationMagic = 0x31564548;  // "HEV1"

// `gradient` empty: no derivatives.
TaskOutcome Evaluate(const StudyDesigns& designs, const Task& task) {
  TaskOutcome o;
  const auto start = std::chrono::steady_clock::now();
  try {
    const std::optional<DesignValues> in = DecodeDesignValues(task.input);
    if (!in) throw std::invalid_argument("a design task whose input is not a design's values");
    if (in->scenario >= designs.scenario_count()) {
      throw std::invalid_argument("a design task of a scenario the study does not have");
    }
    const DesignSpec d = (in->scenario >= 0 ? designs.InScenario(in->scenario) : designs)
                             .Read(in->fixed, in->values);
    const DesignEvaluation e =
        EvaluateDesign(d.design, d.linearization, in->gradient, in->gradient_outputs);
    o.output = EncodeEvaluationValues({e.layout->id(), e.values, e.gradient});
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
TaskOutcome Simulate(const std::string& base_dir, MonteCarloOptions options, const Task& task,
                     int threads) {
  if (threads > 0 && (options.threads <= 0 || options.threads > threads)) options.threads = threads;
  TaskOutcome o;
  try {
    nlohmann::json parsed;
    const auto* local = std::any_cast<nlohmann::json>(&task.local);
    if (!local) parsed = nlohmann::json::parse(task.input);
    const nlohmann::json& document = local ? *local : parsed;
    const DesignSpec design = ParseDesignSpec(document, base_dir, {"monte_carlo"});
    const bool verify = task.kind == study_task::kVerify;
    if (verify) {
      // The task's own settings, its thread count bounded by what the executor gives.
      ObjectReader block(document.at("monte_carlo"), "/monte_carlo");
      MonteCarloOptions own = ReadMonteCarloOptions(block);
      if (threads > 0 && (own.threads <= 0 || own.threads > threads)) own.threads = threads;
      options = own;
    } else {
      options = WithPointSettings(options, document);
    }
    const DesignSimulation s = SimulateDesign(design.design, design.linearization, options);
    nlohmann::json result = verify ? VerificationPointToJson(design.design, s)
                                   : MonteCarloPointToJson(design.design, s);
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

MonteCarloOptions WithPointSettings(MonteCarloOptions options, const nlohmann::json& design) {
  if (design.contains("monte_carlo") && design["monte_carlo"].contains("actuator")) {
    options.actuator = design["monte_carlo"]["actuator"] == "active" ? Actuator::kActive
                                                                     : Actuator::kSemiActiveClipped;
  }
  return options;
}

std::string EncodeDesignValues(const DesignValues& d) {
  Writer w(16 + 8 * (d.fixed.size() + d.values.size()) + 2 * d.gradient.size());
  w.Put(kDesignMagic);
  w.Put(static_cast<std::uint32_t>(d.fixed.size()));
  w.Put(static_cast<std::uint32_t>(d.values.size()));
  w.Put(static_cast<std::uint32_t>(d.gradient.size()));
  w.Put(d.fixed.data(), d.fixed.size());
  w.Put(d.values.data(), d.values.size());
  for (const DesignParameter& p : d.gradient) {
    w.Put(static_cast<std::uint8_t>(p.field));
    w.Put(static_cast<std::uint8_t>(p.axle));
  }
  w.Put(static_cast<std::uint32_t>(d.gradient_outputs.size()));
  for (const std::string& pointer : d.gradient_outputs) {
    w.Put(static_cast<std::uint32_t>(pointer.size()));
    w.PutBytes(pointer);
  }
  w.Put(static_cast<std::int32_t>(d.scenario));
  return w.Take();
}

std::optional<DesignValues> DecodeDesignValues(std::string_view bytes) {
  Reader r(bytes);
  std::uint32_t magic = 0, fixed = 0, values = 0, parameters = 0;
  if (!r.Get(magic) || magic != kDesignMagic || !r.Get(fixed) || !r.Get(values) ||
      !r.Get(parameters) || fixed + static_cast<std::uint64_t>(values) > bytes.size()) {
    return std::nullopt;
  }
  DesignValues d;
  d.fixed.resize(fixed);
  d.values.resize(values);
  if (!r.Get(d.fixed.data(), fixed) || !r.Get(d.values.data(), values)) return std::nullopt;
  for (std::uint32_t k = 0; k < parameters; ++k) {
    std::uint8_t field = 0, axle = 0;
    if (!r.Get(field) || !r.Get(axle) || field > static_cast<std::uint8_t>(kLastDesignField) ||
        axle > 1) {
      return std::nullopt;
    }
    d.gradient.push_back({static_cast<DesignField>(field), axle});
  }
  std::uint32_t outputs = 0;
  if (!r.Get(outputs)) return std::nullopt;
  for (std::uint32_t k = 0; k < outputs; ++k) {
    std::uint32_t size = 0;
    std::string pointer;
    if (!r.Get(size) || !r.GetBytes(pointer, size)) return std::nullopt;
    d.gradient_outputs.push_back(std::move(pointer));
  }
  std::int32_t scenario = -1;
  if (!r.Get(scenario) || scenario < -1 || !r.done()) return std::nullopt;
  d.scenario = scenario;
  return d;
}

std::string EncodeEvaluationValues(const EvaluationValues& e) {
  const size_t g = static_cast<size_t>(e.gradient.size());
  Writer w(28 + 8 * (e.values.size() + g));
  w.Put(kEvaluationMagic);
  w.Put(e.layout);
  w.Put(static_cast<std::uint32_t>(e.values.size()));
  w.Put(static_cast<std::uint32_t>(e.gradient.rows()));
  w.Put(static_cast<std::uint32_t>(e.gradient.cols()));
  w.Put(e.values.data(), e.values.size());
  w.Put(e.gradient.data(), g);
  return w.Take();
}

std::optional<EvaluationValues> DecodeEvaluationValues(std::string_view bytes) {
  Reader r(bytes);
  std::uint32_t magic = 0, values = 0, rows = 0, columns = 0;
  EvaluationValues e;
  if (!r.Get(magic) || magic != kEvaluationMagic || !r.Get(e.layout) || !r.Get(values) ||
      !r.Get(rows) || !r.Get(columns) ||
      values + static_cast<std::uint64_t>(rows) * columns > bytes.size()) {
    return std::nullopt;
  }
  e.values.resize(values);
  e.gradient.resize(rows, columns);
  if (!r.Get(e.values.data(), values) ||
      !r.Get(e.gradient.data(), static_cast<size_t>(e.gradient.size())) || !r.done()) {
    return std::nullopt;
  }
  return e;
}

TaskFunction MakeStudyTaskFunction(std::shared_ptr<const StudyDesigns> designs,
                                   MonteCarloOptions monte_carlo) {
  return [designs = std::move(designs), monte_carlo](const Task& task, int threads) {
    if (task.kind == study_task::kSimulate || task.kind == study_task::kVerify) {
      return Simulate(designs->base_dir(), monte_carlo, task, threads);
    }
    return Evaluate(*designs, task);
  };
}

}  // namespace halfcar
