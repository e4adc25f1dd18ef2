#include "study/design_evaluator.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "base/parallel_for.h"
#include "simulation/monte_carlo_options.h"
#include "spec/design_pointer.h"
#include "spec/json_pointer.h"

// xxHash compiled into this file (no library to link or load).
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace halfcar {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
void Append(std::string& out, const T* data, size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

}  // namespace

std::optional<double> DesignOutcome::Value(std::string_view pointer) const {
  if (!layout) return std::nullopt;
  const std::optional<int> entry = layout->Find(pointer);
  if (!entry) return std::nullopt;
  const OutputLayout::Entry& e = layout->entries()[static_cast<size_t>(*entry)];
  const OutputKind kind = e.declaration().kind;
  if (kind != OutputKind::kNumber && kind != OutputKind::kCount) return std::nullopt;
  return values[static_cast<size_t>(e.offset)];
}

thread_local DesignEvaluator::Stream* DesignEvaluator::stream_ = nullptr;

const char* ToString(EvaluationSource source) {
  switch (source) {
    case EvaluationSource::kComputed: return "computed";
    case EvaluationSource::kStore: return "store";
    case EvaluationSource::kRepeat: return "repeat";
  }
  return "?";
}

DesignEvaluator::DesignEvaluator(std::shared_ptr<const StudyDesigns> designs, EvaluationStore* store)
    : designs_(std::move(designs)), store_(store),
      function_(MakeStudyTaskFunction(designs_, MonteCarloOptions{})),
      fixed_values_(designs_->fixed_paths().size(), kNaN) {
  main_.owner = this;
  SetGradient({});
}

DesignEvaluator::DesignEvaluator(nlohmann::json design, std::string base_dir,
                                 std::vector<std::string> variable_paths, EvaluationStore* store,
                                 std::vector<std::string> fixed_paths)
    : DesignEvaluator(std::make_shared<const StudyDesigns>(std::move(design), std::move(base_dir),
                                                           std::move(fixed_paths),
                                                           std::move(variable_paths)),
                      store) {}

void DesignEvaluator::SetMetrics(std::vector<std::string> metric_names,
                                 std::vector<std::string> required) {
  metric_names_ = std::move(metric_names);
  required_ = std::move(required);
  sources_.clear();
  for (const std::string& name : metric_names_) {
    MetricSource source;
    source.output = name;
    const std::string_view scenario = designs_->scenario_count() > 0 ? ScenarioOf(name) : std::string_view();
    if (!scenario.empty()) {
      source.output = std::string(ScenarioOutput(name));
      for (int k = 0; k < designs_->scenario_count(); ++k) {
        if (designs_->scenario(k).name == scenario) source.scenario = k;
      }
      for (ScenarioAggregate a : {ScenarioAggregate::kMax, ScenarioAggregate::kMean, ScenarioAggregate::kWeighted}) {
        if (scenario == ToString(a)) source.over = a;
      }
      // A name that is neither resolves to no output (NaN), as an unknown pointer does.
      if (source.scenario < 0 && source.over == ScenarioAggregate::kNone) source.output.clear();
    }
    sources_.push_back(std::move(source));
  }
  std::lock_guard lock(layouts_mutex_);
  places_.clear();
}

void DesignEvaluator::SetGradient(std::vector<DesignParameter> parameters,
                                  std::vector<std::string> outputs) {
  gradient_ = std::move(parameters);
  gradient_outputs_ = gradient_.empty() ? std::vector<std::string>{} : std::move(outputs);
  // A record with gradients answers more than one without: they are different records. The
  // study's designs and the gradient's parameters and outputs are named by a digest, the
  // values follow.
  std::string context = designs_->context() + "\ngradient";
  for (const DesignParameter& p : gradient_) context += " " + PointerOf(p);
  if (!gradient_outputs_.empty()) {
    context += "\nof";
    for (const std::string& o : gradient_outputs_) context += " " + o;
  }
  const auto digest = [&](const std::string& designs) {
    const std::string text = designs + context.substr(designs_->context().size());
    const XXH128_hash_t h = XXH3_128bits(text.data(), text.size());
    std::string prefix;
    Append(prefix, &h.low64, 1);
    Append(prefix, &h.high64, 1);
    return prefix;
  };
  key_prefix_ = digest(designs_->context());
  // A scenario's designs are its patched design's: a record serves every study that has the
  // same scenario, whatever the others.
  scenario_prefixes_.clear();
  for (int k = 0; k < designs_->scenario_count(); ++k) {
    scenario_prefixes_.push_back(digest(designs_->InScenario(k).context()));
  }
  std::lock_guard lock(layouts_mutex_);
  places_.clear();
}

DesignValues DesignEvaluator::ValuesOf(const std::vector<double>& values) const {
  return {fixed_values_, designs_->ScenarioValues(values, -1), gradient_, gradient_outputs_};
}

std::vector<DesignValues> DesignEvaluator::ScenarioValuesOf(const std::vector<double>& point) const {
  const int count = designs_->scenario_count();
  if (count == 0) return {ValuesOf(point)};
  std::vector<DesignValues> out;
  for (int k = 0; k < count; ++k) {
    out.push_back({fixed_values_, designs_->ScenarioValues(point, k), gradient_, gradient_outputs_, k});
  }
  return out;
}

std::string DesignEvaluator::RowKey(const std::vector<std::string>& keys) {
  if (keys.size() == 1) return keys.front();
  std::string key;
  for (const std::string& k : keys) key += k;
  return key;
}

std::string DesignEvaluator::KeyOf(const DesignValues& design) const {
  std::string key = design.scenario >= 0 ? scenario_prefixes_.at(static_cast<size_t>(design.scenario))
                                         : key_prefix_;
  Append(key, design.fixed.data(), design.fixed.size());
  Append(key, design.values.data(), design.values.size());
  return key;
}

Task DesignEvaluator::TaskOf(const DesignValues& design) const {
  return {study_task::kEvaluate, 1, EncodeDesignValues(design), {}};
}

void DesignEvaluator::SetFixed(std::vector<double> values) {
  if (values.size() != designs_->fixed_paths().size()) {
    throw std::invalid_argument("DesignEvaluator::SetFixed: one value per fixed path");
  }
  fixed_values_ = std::move(values);
}

nlohmann::json DesignEvaluator::DesignAt(const std::vector<double>& values) const {
  return DesignAt(values, fixed_values_);
}

nlohmann::json DesignEvaluator::DesignAt(const std::vector<double>& values,
                                         const std::vector<double>& fixed_values) const {
  return designs_->Document(fixed_values, designs_->ScenarioValues(values, -1));
}

nlohmann::json DesignEvaluator::ScenarioDesignAt(const std::vector<double>& values, int s) const {
  return designs_->InScenario(s).Document(fixed_values_, designs_->ScenarioValues(values, s));
}

DesignOutcome DesignEvaluator::OutcomeOf(const std::string& key, const DesignValues& design,
                                         bool ok, std::string reason, const std::string& output,
                                         double wall_time) const {
  DesignOutcome o;
  o.key = key;
  o.ok = ok;
  o.reason = std::move(reason);
  o.wall_time = wall_time;
  if (!ok) return o;
  std::optional<EvaluationValues> decoded = DecodeEvaluationValues(output);
  if (decoded) {
    std::lock_guard lock(layouts_mutex_);
    auto it = layouts_.find(decoded->layout);
    if (it == layouts_.end()) {
      // The first outcome of a layout: the one the design's shape gives, if it is that one.
      try {
        std::shared_ptr<const OutputLayout> layout =
            LayoutOf(ShapeOf((design.scenario >= 0 ? designs_->InScenario(design.scenario) : *designs_)
                                 .Read(design.fixed, design.values)
                                 .design));
        if (layout->id() == decoded->layout) it = layouts_.emplace(layout->id(), layout).first;
      } catch (const InputError&) {
      }
    }
    if (it != layouts_.end() && static_cast<int>(decoded->values.size()) == it->second->value_count()) {
      o.layout = it->second;
      o.values = std::move(decoded->values);
      o.gradient = std::move(decoded->gradient);
      return o;
    }
  }
  o.ok = false;
  o.reason = "evaluation error: the evaluation's outputs are not in the layout of this design";
  return o;
}

const DesignEvaluator::MetricPlaces& DesignEvaluator::PlacesIn(
    const std::shared_ptr<const OutputLayout>& layout) const {
  std::lock_guard lock(layouts_mutex_);
  auto [it, inserted] = places_.try_emplace(layout->id());
  if (!inserted) return it->second;
  MetricPlaces& p = it->second;
  std::vector<int> differentiable_row(layout->entries().size(), -1);
  for (size_t r = 0; r < layout->differentiable().size(); ++r) {
    differentiable_row[static_cast<size_t>(layout->differentiable()[r])] = static_cast<int>(r);
  }
  for (const MetricSource& source : sources_) {
    const std::optional<int> entry = layout->Find(source.output);
    const OutputKind kind = entry ? layout->entries()[static_cast<size_t>(*entry)].declaration().kind
                                  : OutputKind::kLabel;
    // A label's value is its index (a column of strings); a matrix is no metric.
    const bool scalar = entry && kind != OutputKind::kMatrix;
    p.offset.push_back(scalar ? layout->entries()[static_cast<size_t>(*entry)].offset : -1);
    p.gradient_row.push_back(scalar ? differentiable_row[static_cast<size_t>(*entry)] : -1);
  }
  for (const std::string& metric : required_) {
    const auto at = std::find(metric_names_.begin(), metric_names_.end(), metric);
    p.required.push_back(at == metric_names_.end() ? -1 : static_cast<int>(at - metric_names_.begin()));
  }
  return p;
}

// Delivers a batch's computed outcomes: stored (a transaction per 0.2 s of their computing,
// and one when the batch ends) and handed to whoever waits for them.
class DesignEvaluator::BatchSink final : public TaskSink {
 public:
  BatchSink(DesignEvaluator& evaluator, const std::vector<DesignValues>& designs,
            const std::vector<std::string>& keys, const std::vector<size_t>& task_design,
            const std::function<void(long)>& done, long settled)
      : evaluator_(evaluator), designs_(designs), keys_(keys), task_design_(task_design),
        done_(done), settled_(settled) {}

  void Deliver(size_t index, TaskOutcome outcome) override {
    const size_t k = task_design_[index];
    if (evaluator_.store_) {
      evaluator_.store_->Buffer(keys_[k], {outcome.ok(), outcome.reason,
                                           outcome.ok() ? outcome.output : std::string(),
                                           outcome.wall_time});
      buffered_seconds_ += std::max(outcome.wall_time, 0.0);
    }
    DesignOutcome o = evaluator_.OutcomeOf(keys_[k], designs_[k], outcome.ok(),
                                           std::move(outcome.reason), outcome.output,
                                           outcome.wall_time);
    ++evaluator_.computed_;
    {
      std::lock_guard lock(evaluator_.mutex_);
      evaluator_.computed_here_[static_cast<size_t>(evaluator_.DesignIdLocked(o.key))] = true;
    }
    evaluator_.Complete(keys_[k], std::move(o));
    if (done_) done_(++settled_);
  }

  // Commits once the outcomes buffered since the last commit took kCommitEvery of computing
  // (and Settle once more when the batch ends): a transaction per design would cost more
  // than many designs' computing, and Ctrl-C or kill -9 loses less than that much computing,
  // which the next run repeats. A design that alone took longer is committed as it arrives.
  void Flush() override {
    if (!evaluator_.store_ || buffered_seconds_ < kCommitEvery) return;
    evaluator_.store_->Commit();
    buffered_seconds_ = 0;
  }

 private:
  DesignEvaluator& evaluator_;
  const std::vector<DesignValues>& designs_;
  const std::vector<std::string>& keys_;
  const std::vector<size_t>& task_design_;
  const std::function<void(long)>& done_;
  long settled_;
  static constexpr double kCommitEvery = 0.2;  // [s] of computing
  double buffered_seconds_ = 0;                // of the outcomes not yet committed
};

void DesignEvaluator::Complete(const std::string& key, DesignOutcome outcome) {
  std::lock_guard lock(mutex_);
  const auto it = pending_.find(key);
  if (it == pending_.end()) return;
  it->second->outcome = std::move(outcome);
  it->second->done = true;
  pending_.erase(it);
  settled_.notify_all();
}

std::vector<DesignOutcome> DesignEvaluator::Settle(const std::vector<DesignValues>& designs,
                                                   const std::vector<std::string>& keys,
                                                   TaskExecutor& executor,
                                                   const std::function<void(long)>& done) {
  const size_t n = keys.size();
  std::vector<std::shared_ptr<Pending>> slots(n);
  std::vector<size_t> owned;
  {
    std::lock_guard lock(mutex_);
    for (size_t k = 0; k < n; ++k) {
      auto [it, inserted] = pending_.try_emplace(keys[k]);
      if (inserted) {
        it->second = std::make_shared<Pending>();
        owned.push_back(k);
      }
      slots[k] = it->second;
    }
  }
  // Designs of this batch: from the store, else computed. Lookups happen here, after the
  // design is claimed, so a record being written by another batch is never missed.
  long settled = 0;
  std::vector<Task> tasks;
  std::vector<size_t> task_design;
  try {
    for (size_t k : owned) {
      std::optional<StoredEvaluation> stored;
      if (store_) stored = store_->Find(keys[k]);
      if (!stored) {
        tasks.push_back(TaskOf(designs[k]));
        task_design.push_back(k);
        continue;
      }
      DesignOutcome o = OutcomeOf(keys[k], designs[k], stored->ok, stored->reason,
                                  stored->output, stored->wall_time);
      o.from_store = true;
      Complete(keys[k], std::move(o));
      if (done) done(++settled);
    }
    BatchSink sink(*this, designs, keys, task_design, done, settled);
    if (!tasks.empty()) executor.Run(tasks, sink);
    if (store_) store_->Commit();
  } catch (...) {
    // The designs computed so far are kept (the next run need not repeat them), unless the
    // store itself is what failed.
    if (store_) {
      try {
        store_->Commit();
      } catch (...) {
      }
    }
    // Whoever waits for a design of this batch must not wait forever.
    std::lock_guard lock(mutex_);
    for (size_t k : owned) {
      if (slots[k]->done) continue;
      slots[k]->abandoned = slots[k]->done = true;
      pending_.erase(keys[k]);
    }
    settled_.notify_all();
    throw;
  }
  std::vector<DesignOutcome> outcomes(n);
  std::unique_lock lock(mutex_);
  for (size_t k = 0; k < n; ++k) {
    settled_.wait(lock, [&] { return slots[k]->done; });
    if (slots[k]->abandoned) {
      throw std::runtime_error("the evaluation of a design was abandoned by a failed batch");
    }
    outcomes[k] = slots[k]->outcome;
  }
  return outcomes;
}

DesignEvaluator::Stream& DesignEvaluator::CurrentStreamLocked() {
  return stream_ && stream_->owner == this ? *stream_ : main_;
}

std::vector<std::vector<long>> DesignEvaluator::ReservePositions(long count, long first_order) {
  std::lock_guard lock(mutex_);
  Stream& stream = CurrentStreamLocked();
  long base = first_order;
  if (base < 0) {
    base = stream.next;
    stream.next += count;
  }
  std::vector<std::vector<long>> positions(static_cast<size_t>(count), stream.prefix);
  for (long i = 0; i < count; ++i) positions[static_cast<size_t>(i)].push_back(base + i);
  return positions;
}

DesignOutcome DesignEvaluator::EvaluateDesign(const std::vector<double>& values) {
  const DesignValues design = ValuesOf(values);
  LocalTaskExecutor here(function_, 1);
  return Settle({design}, {KeyOf(design)}, here, nullptr).front();
}

std::vector<DesignOutcome> DesignEvaluator::EvaluateScenarios(const std::vector<double>& values) {
  const std::vector<DesignValues> designs = ScenarioValuesOf(values);
  std::vector<std::string> keys;
  for (const DesignValues& d : designs) keys.push_back(KeyOf(d));
  LocalTaskExecutor here(function_, static_cast<int>(std::min<size_t>(designs.size(), static_cast<size_t>(threads_))));
  return Settle(designs, keys, here, nullptr);
}

ProblemEvaluation DesignEvaluator::Metrics(const std::vector<DesignOutcome>& outcomes) const {
  if (designs_->scenario_count() == 0) return Metrics(outcomes.front());
  ProblemEvaluation e;
  e.ok = true;
  for (size_t k = 0; k < outcomes.size(); ++k) {
    e.wall_time += outcomes[k].wall_time;
    if (!outcomes[k].ok && e.ok) {
      e.ok = false;
      e.reason = "scenario " + designs_->scenario(static_cast<int>(k)).name + ": " + outcomes[k].reason;
    }
  }
  const Eigen::Index m = static_cast<Eigen::Index>(metric_names_.size());
  const Eigen::Index columns = static_cast<Eigen::Index>(designs_->columns().size());
  e.metrics = Eigen::VectorXd::Constant(m, kNaN);
  const bool exact = !gradient_.empty();
  if (exact) e.jacobian = Eigen::MatrixXd::Constant(m, columns, kNaN);
  if (!e.ok) return e;
  std::vector<const MetricPlaces*> places;
  for (const DesignOutcome& o : outcomes) places.push_back(&PlacesIn(o.layout));
  // Metric i of scenario k, and its derivatives along the point's values (all NaN if the
  // output has none).
  Eigen::RowVectorXd row(columns);
  const auto value = [&](Eigen::Index i, size_t k) {
    const int offset = places[k]->offset[static_cast<size_t>(i)];
    return offset >= 0 ? outcomes[k].values[static_cast<size_t>(offset)] : kNaN;
  };
  const auto derivative = [&](Eigen::Index i, size_t k) {
    row.setConstant(kNaN);
    const int r = places[k]->gradient_row[static_cast<size_t>(i)];
    const Eigen::MatrixXd& g = outcomes[k].gradient;
    if (!exact || r < 0 || r >= g.rows() || g.cols() != static_cast<Eigen::Index>(gradient_.size())) return;
    row.setZero();
    for (Eigen::Index j = 0; j < g.cols(); ++j) {
      row[static_cast<Eigen::Index>(designs_->ColumnOf(static_cast<size_t>(j), static_cast<int>(k)))] += g(r, j);
    }
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    const MetricSource& source = sources_[static_cast<size_t>(i)];
    if (source.scenario >= 0) {
      const size_t k = static_cast<size_t>(source.scenario);
      e.metrics[i] = value(i, k);
      if (exact) {
        derivative(i, k);
        e.jacobian.row(i) = row;
      }
      continue;
    }
    if (source.over == ScenarioAggregate::kNone) continue;
    if (source.over == ScenarioAggregate::kMax) {
      // The first scenario of the largest value (NaN if any is NaN); the derivative is that
      // scenario's (where two tie the max has none: the epigraph form is what gradient-based
      // optimizers see).
      size_t worst = 0;
      bool nan = false;
      for (size_t k = 0; k < outcomes.size(); ++k) {
        const double v = value(i, k);
        nan = nan || std::isnan(v);
        if (v > value(i, worst)) worst = k;
      }
      e.metrics[i] = nan ? kNaN : value(i, worst);
      if (exact && !nan) {
        derivative(i, worst);
        e.jacobian.row(i) = row;
      }
      continue;
    }
    double sum = 0;
    Eigen::RowVectorXd gradient = Eigen::RowVectorXd::Zero(columns);
    const std::vector<double> shares = designs_->AggregateShares(source.over);
    for (size_t k = 0; k < outcomes.size(); ++k) {
      const double w = shares[k];
      sum += w * value(i, k);
      if (exact) {
        derivative(i, k);
        gradient += w * row;
      }
    }
    e.metrics[i] = sum;
    if (exact) e.jacobian.row(i) = gradient;
  }
  for (size_t r = 0; r < required_.size(); ++r) {
    const int i = places.front()->required[r];
    if (i < 0 || !std::isfinite(e.metrics[i])) {
      e.ok = false;
      e.reason = "metric " + required_[r] + " is not a finite number in this design's output";
      break;
    }
  }
  return e;
}

ProblemEvaluation DesignEvaluator::Metrics(const DesignOutcome& outcome) const {
  ProblemEvaluation e;
  e.ok = outcome.ok;
  e.reason = outcome.reason;
  e.wall_time = outcome.wall_time;
  const Eigen::Index m = static_cast<Eigen::Index>(metric_names_.size());
  e.metrics = Eigen::VectorXd::Constant(m, kNaN);
  if (!gradient_.empty()) {
    e.jacobian = Eigen::MatrixXd::Constant(m, static_cast<Eigen::Index>(gradient_.size()), kNaN);
  }
  if (!outcome.ok) return e;
  const MetricPlaces& places = PlacesIn(outcome.layout);
  for (Eigen::Index i = 0; i < m; ++i) {
    const int offset = places.offset[static_cast<size_t>(i)];
    if (offset >= 0) e.metrics[i] = outcome.values[static_cast<size_t>(offset)];
    const int row = places.gradient_row[static_cast<size_t>(i)];
    if (!gradient_.empty() && row >= 0 && row < outcome.gradient.rows() &&
        outcome.gradient.cols() == e.jacobian.cols()) {
      e.jacobian.row(i) = outcome.gradient.row(row);
    }
  }
  for (size_t k = 0; k < required_.size(); ++k) {
    const int i = places.required[k];
    if (i < 0 || !std::isfinite(e.metrics[i])) {
      e.ok = false;
      e.reason = "metric " + required_[k] + " is not a finite number in this design's output";
      break;
    }
  }
  return e;
}

ProblemEvaluation DesignEvaluator::Evaluate(const std::vector<double>& values, long order) {
  std::vector<long> position = ReservePositions(1, order).front();
  if (designs_->scenario_count() > 0) {
    const std::vector<DesignValues> designs = ScenarioValuesOf(values);
    std::vector<std::string> keys;
    for (const DesignValues& d : designs) keys.push_back(KeyOf(d));
    LocalTaskExecutor here(function_, static_cast<int>(std::min<size_t>(designs.size(), static_cast<size_t>(threads_))));
    const std::vector<DesignOutcome> outcomes = Settle(designs, keys, executor_ ? *executor_ : here, nullptr);
    std::lock_guard lock(mutex_);
    RecordLocked(outcomes, values, std::move(position));
    return rows_.back().evaluation;
  }
  const DesignValues design = ValuesOf(values);
  LocalTaskExecutor here(function_, 1);
  const DesignOutcome outcome =
      Settle({design}, {KeyOf(design)}, executor_ ? *executor_ : here, nullptr).front();
  std::lock_guard lock(mutex_);
  RecordLocked(outcome, values, std::move(position));
  return Metrics(outcome);
}

std::vector<ProblemEvaluation> DesignEvaluator::EvaluateBatch(
    const std::vector<std::vector<double>>& points, int threads, long first_order,
    const std::function<void(long)>& done) {
  std::vector<std::vector<long>> positions =
      ReservePositions(static_cast<long>(points.size()), first_order);
  // Each distinct design is settled once, for the first point that names it; with scenarios
  // a point names one design per scenario.
  std::vector<std::vector<size_t>> first_of(points.size());
  std::vector<DesignValues> designs;
  std::vector<std::string> keys;
  {
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < points.size(); ++i) {
      for (DesignValues& design : ScenarioValuesOf(points[i])) {
        std::string key = KeyOf(design);
        const auto [it, inserted] = seen.emplace(key, keys.size());
        if (inserted) {
          designs.push_back(std::move(design));
          keys.push_back(std::move(key));
        }
        first_of[i].push_back(it->second);
      }
    }
  }
  LocalTaskExecutor here(function_, threads);
  // Progress counts points: with scenarios, a point per scenario count of designs.
  const long per_point = std::max(1, designs_->scenario_count());
  const std::function<void(long)> settled =
      done && per_point > 1 ? std::function<void(long)>([&done, per_point](long k) { done(k / per_point); }) : done;
  const std::vector<DesignOutcome> outcomes =
      Settle(designs, keys, executor_ ? *executor_ : here, settled);
  std::vector<ProblemEvaluation> results;
  results.reserve(points.size());
  std::lock_guard lock(mutex_);
  for (size_t i = 0; i < points.size(); ++i) {
    if (designs_->scenario_count() == 0) {
      RecordLocked(outcomes[first_of[i].front()], points[i], std::move(positions[i]));
    } else {
      std::vector<DesignOutcome> mine;
      for (size_t k : first_of[i]) mine.push_back(outcomes[k]);
      RecordLocked(mine, points[i], std::move(positions[i]));
    }
    results.push_back(rows_.back().evaluation);
  }
  return results;
}

void DesignEvaluator::RunIndependent(int count, int concurrency,
                                     const std::function<void(int)>& job) {
  std::vector<Stream> streams(static_cast<size_t>(std::max(count, 0)));
  {
    std::lock_guard lock(mutex_);
    Stream& parent = CurrentStreamLocked();
    std::vector<long> prefix = parent.prefix;
    prefix.push_back(parent.next++);
    for (size_t i = 0; i < streams.size(); ++i) {
      streams[i].owner = this;
      streams[i].prefix = prefix;
      streams[i].prefix.push_back(static_cast<long>(i));
    }
  }
  std::vector<std::exception_ptr> errors(streams.size());
  ParallelFor(count, std::max(1, concurrency), [&](long i) {
    Stream* saved = stream_;
    stream_ = &streams[static_cast<size_t>(i)];
    try {
      job(static_cast<int>(i));
    } catch (...) {
      errors[static_cast<size_t>(i)] = std::current_exception();
    }
    stream_ = saved;
  });
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

void DesignEvaluator::RecordLocked(const DesignOutcome& outcome, const std::vector<double>& values,
                                   std::vector<long> position) {
  if (taken_ > 0 && !(last_taken_ < position)) {
    throw std::logic_error("DesignEvaluator: a row recorded after TakeRecords sorts before the rows taken");
  }
  ProblemEvaluation e = Metrics(outcome);
  if (!e.ok) ++failed_;
  rows_.push_back({std::move(position), DesignIdLocked(outcome.key), fixed_values_, values,
                   std::move(e)});
}

void DesignEvaluator::RecordLocked(const std::vector<DesignOutcome>& outcomes,
                                   const std::vector<double>& values, std::vector<long> position) {
  if (taken_ > 0 && !(last_taken_ < position)) {
    throw std::logic_error("DesignEvaluator: a row recorded after TakeRecords sorts before the rows taken");
  }
  ProblemEvaluation e = Metrics(outcomes);
  if (!e.ok) ++failed_;
  std::vector<std::string> keys;
  bool computed = false;
  for (const DesignOutcome& o : outcomes) {
    keys.push_back(o.key);
    computed = computed || !o.from_store;
  }
  const long design = DesignIdLocked(RowKey(keys));
  // Computed in this run if any of its scenarios was.
  if (computed) computed_here_[static_cast<size_t>(design)] = true;
  rows_.push_back({std::move(position), design, fixed_values_, values, std::move(e)});
}

long DesignEvaluator::DesignIdLocked(const std::string& key) {
  const long number = numbering_.NumberOf(key);
  if (number == static_cast<long>(computed_here_.size())) computed_here_.push_back(false);
  return number;
}

std::vector<EvaluationRecord> DesignEvaluator::RecordsLocked() const {
  std::vector<const Row*> sorted;
  sorted.reserve(rows_.size());
  for (const Row& row : rows_) sorted.push_back(&row);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Row* a, const Row* b) { return a->position < b->position; });
  // The source follows the row order: the first row of a design computed in this run is
  // "computed", a first row of a design found in the store "store", any later one "repeat".
  std::vector<bool> seen = taken_design_;
  seen.resize(computed_here_.size(), false);
  std::vector<EvaluationRecord> out;
  out.reserve(sorted.size());
  for (const Row* row : sorted) {
    EvaluationSource source = EvaluationSource::kRepeat;
    const auto design = static_cast<size_t>(row->design);
    if (!seen[design]) {
      seen[design] = true;
      source = computed_here_[design] ? EvaluationSource::kComputed : EvaluationSource::kStore;
    }
    out.push_back({taken_ + static_cast<long>(out.size()), row->fixed, row->values,
                   row->evaluation, source});
  }
  return out;
}

std::vector<EvaluationRecord> DesignEvaluator::records() const {
  std::lock_guard lock(mutex_);
  return RecordsLocked();
}

std::vector<EvaluationRecord> DesignEvaluator::TakeRecords() {
  std::lock_guard lock(mutex_);
  std::vector<EvaluationRecord> out = RecordsLocked();
  if (out.empty()) return out;
  taken_design_.resize(computed_here_.size(), false);
  for (const Row& row : rows_) {
    taken_design_[static_cast<size_t>(row.design)] = true;
    if (last_taken_ < row.position) last_taken_ = row.position;
  }
  for (const EvaluationRecord& r : out) {
    taken_from_store_ += r.source == EvaluationSource::kStore;
    taken_repeated_ += r.source == EvaluationSource::kRepeat;
  }
  taken_ += static_cast<long>(out.size());
  rows_.clear();
  rows_.shrink_to_fit();
  return out;
}

long DesignEvaluator::rows() const {
  std::lock_guard lock(mutex_);
  return taken_ + static_cast<long>(rows_.size());
}

long DesignEvaluator::from_store() const {
  std::lock_guard lock(mutex_);
  const auto r = RecordsLocked();
  return taken_from_store_ +
         std::count_if(r.begin(), r.end(),
                       [](const EvaluationRecord& e) { return e.source == EvaluationSource::kStore; });
}

long DesignEvaluator::repeated() const {
  std::lock_guard lock(mutex_);
  const auto r = RecordsLocked();
  return taken_repeated_ +
         std::count_if(r.begin(), r.end(),
                       [](const EvaluationRecord& e) { return e.source == EvaluationSource::kRepeat; });
}

}  // namespace halfcar
