#include "study/design_evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "report/evaluation_report.h"
#include "solver/sensitivity.h"
#include "spec/design_pointer.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"

namespace halfcar {

namespace {

std::string GradientKey(const std::vector<DesignParameter>& parameters) {
  std::string key;
  for (const DesignParameter& p : parameters) key += (key.empty() ? "" : ",") + PointerOf(p);
  return key;
}

}  // namespace

const char* ToString(EvaluationSource source) {
  switch (source) {
    case EvaluationSource::kComputed: return "computed";
    case EvaluationSource::kStore: return "store";
    case EvaluationSource::kRepeat: return "repeat";
  }
  return "?";
}

DesignEvaluator::DesignEvaluator(nlohmann::json design, std::string base_dir,
                                 std::vector<std::string> variable_paths, EvaluationStore* store)
    : design_(std::move(design)), base_dir_(std::move(base_dir)),
      variable_paths_(std::move(variable_paths)), store_(store) {}

void DesignEvaluator::SetMetrics(std::vector<std::string> metric_names,
                                 std::vector<std::string> required) {
  metric_names_ = std::move(metric_names);
  required_ = std::move(required);
}

void DesignEvaluator::SetGradient(std::vector<DesignParameter> parameters) {
  gradient_ = std::move(parameters);
}

void DesignEvaluator::SetFixed(std::vector<std::string> paths, std::vector<double> values) {
  fixed_paths_ = std::move(paths);
  fixed_values_ = std::move(values);
}

nlohmann::json DesignEvaluator::DesignAt(const std::vector<double>& values) const {
  return DesignAt(values, fixed_values_);
}

nlohmann::json DesignEvaluator::DesignAt(const std::vector<double>& values,
                                         const std::vector<double>& fixed_values) const {
  return ApplyVariables(ApplyVariables(design_, fixed_paths_, fixed_values), variable_paths_,
                        values);
}

DesignOutcome DesignEvaluator::EvaluateDesign(const std::vector<double>& values) {
  const nlohmann::json design = DesignAt(values);
  // A record with gradients answers more than one without: they are different records.
  const std::string key =
      (gradient_.empty() ? "" : "gradient " + GradientKey(gradient_) + " ") +
      CanonicalDesignText(design);
  if (store_) {
    if (auto stored = store_->Find(key)) {
      DesignOutcome o;
      o.ok = stored->ok;
      o.reason = stored->reason;
      o.output = o.ok ? nlohmann::json::parse(stored->output) : nlohmann::json();
      o.wall_time = stored->wall_time;
      o.from_store = true;
      o.key = key;
      return o;
    }
  }
  DesignOutcome o;
  o.key = key;
  const auto start = std::chrono::steady_clock::now();
  try {
    const DesignSpec d = ParseDesignSpec(design, base_dir_);
    const EquivalentLinearSolution e = SolveEquivalentLinearization(d.design, d.linearization);
    if (gradient_.empty()) {
      o.output = EvaluationToJson(d.design, d.linearization, e, nullptr);
    } else {
      const DesignSensitivity s = ComputeDesignSensitivity(d.design, e, gradient_);
      o.output = EvaluationToJson(d.design, d.linearization, e, nullptr, &s);
    }
    o.output.erase("spec");
    o.ok = true;
  } catch (const InputError& e) {
    o.reason = std::string("invalid design: ") + e.what();
  } catch (const SolverError& e) {
    o.reason = e.what();
  } catch (const std::exception& e) {
    o.reason = std::string("evaluation error: ") + e.what();
  }
  o.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (store_) {
    store_->Put(key, {o.ok, o.reason, o.ok ? o.output.dump() : std::string(), o.wall_time});
  }
  ++computed_;
  {
    std::lock_guard lock(mutex_);
    computed_here_.insert(key);
  }
  return o;
}

ProblemEvaluation DesignEvaluator::Metrics(const DesignOutcome& outcome) const {
  ProblemEvaluation e;
  e.ok = outcome.ok;
  e.reason = outcome.reason;
  e.wall_time = outcome.wall_time;
  e.metrics = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(metric_names_.size()),
                                        std::numeric_limits<double>::quiet_NaN());
  if (!outcome.ok) return e;
  for (size_t i = 0; i < metric_names_.size(); ++i) {
    if (auto v = ReadMetric(outcome.output, metric_names_[i])) e.metrics[i] = *v;
  }
  if (!gradient_.empty()) {
    const nlohmann::json* g = outcome.output.contains("gradient") ? &outcome.output["gradient"] : nullptr;
    e.jacobian = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(metric_names_.size()),
                                           static_cast<Eigen::Index>(gradient_.size()),
                                           std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; g && i < metric_names_.size(); ++i) {
      const auto row = g->find(metric_names_[i]);
      if (row == g->end()) continue;
      for (size_t k = 0; k < gradient_.size(); ++k) {
        const auto v = row->find(PointerOf(gradient_[k]));
        if (v != row->end() && v->is_number()) e.jacobian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = v->get<double>();
      }
    }
  }
  for (const auto& metric : required_) {
    const auto v = ReadMetric(outcome.output, metric);
    if (!v || !std::isfinite(*v)) {
      e.ok = false;
      e.reason = "metric " + metric + " is not a finite number in this design's output";
      break;
    }
  }
  return e;
}

ProblemEvaluation DesignEvaluator::Evaluate(const std::vector<double>& values, long order) {
  const DesignOutcome outcome = EvaluateDesign(values);
  std::lock_guard lock(mutex_);
  return RecordLocked(outcome, values, order >= 0 ? order : sequence_++);
}

std::vector<ProblemEvaluation> DesignEvaluator::EvaluateBatch(
    const std::vector<std::vector<double>>& points, int threads, long first_order,
    const std::function<void(long)>& done) {
  long base = first_order;
  if (base < 0) {
    std::lock_guard lock(mutex_);
    base = sequence_;
    sequence_ += static_cast<long>(points.size());
  }
  // Each distinct design is computed once, by the first point that names it.
  std::vector<size_t> first_of(points.size());
  std::vector<size_t> unique;
  {
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < points.size(); ++i) {
      const auto [it, inserted] =
          seen.emplace(CanonicalDesignText(DesignAt(points[i])), unique.size());
      if (inserted) unique.push_back(i);
      first_of[i] = it->second;
    }
  }
  std::vector<DesignOutcome> outcomes(unique.size());
  std::atomic<long> finished{0};
  ParallelFor(static_cast<long>(unique.size()), threads, [&](long k) {
    outcomes[static_cast<size_t>(k)] = EvaluateDesign(points[unique[static_cast<size_t>(k)]]);
    if (done) done(++finished);
  });
  std::vector<ProblemEvaluation> results;
  results.reserve(points.size());
  std::lock_guard lock(mutex_);
  for (size_t i = 0; i < points.size(); ++i) {
    results.push_back(RecordLocked(outcomes[first_of[i]], points[i], base + static_cast<long>(i)));
  }
  return results;
}

ProblemEvaluation DesignEvaluator::RecordLocked(const DesignOutcome& outcome,
                                                const std::vector<double>& values, long order) {
  ProblemEvaluation e = Metrics(outcome);
  if (!e.ok) ++failed_;
  EvaluationSource source = EvaluationSource::kRepeat;
  if (recorded_.insert(outcome.key).second) {
    source = computed_here_.count(outcome.key) ? EvaluationSource::kComputed : EvaluationSource::kStore;
  }
  if (source == EvaluationSource::kStore) ++from_store_;
  if (source == EvaluationSource::kRepeat) ++repeated_;
  records_.push_back({order, fixed_values_, values, e, source});
  return e;
}

std::vector<EvaluationRecord> DesignEvaluator::records() const {
  std::lock_guard lock(mutex_);
  std::vector<EvaluationRecord> out = records_;
  std::stable_sort(out.begin(), out.end(),
                   [](const EvaluationRecord& a, const EvaluationRecord& b) { return a.order < b.order; });
  return out;
}

}  // namespace halfcar
