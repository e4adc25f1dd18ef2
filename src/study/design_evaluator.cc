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
#include "study/study_tasks.h"

namespace halfcar {

namespace {

std::string GradientKey(const std::vector<DesignParameter>& parameters) {
  std::string key;
  for (const DesignParameter& p : parameters) key += (key.empty() ? "" : ",") + PointerOf(p);
  return key;
}

}  // namespace

thread_local DesignEvaluator::Stream* DesignEvaluator::stream_ = nullptr;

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
      variable_paths_(std::move(variable_paths)), store_(store),
      function_(MakeStudyTaskFunction(base_dir_, MonteCarloOptions{})) {
  main_.owner = this;
}

void DesignEvaluator::SetMetrics(std::vector<std::string> metric_names,
                                 std::vector<std::string> required) {
  metric_names_ = std::move(metric_names);
  required_ = std::move(required);
}

void DesignEvaluator::SetGradient(std::vector<DesignParameter> parameters) {
  gradient_ = std::move(parameters);
}

std::string DesignEvaluator::KeyOf(const nlohmann::json& design) const {
  // A record with gradients answers more than one without: they are different records.
  return (gradient_.empty() ? "" : "gradient " + GradientKey(gradient_) + " ") +
         CanonicalDesignText(design);
}

Task DesignEvaluator::TaskOf(const nlohmann::json& design) const {
  if (gradient_.empty()) return {study_task::kEvaluate, 1, design.dump(), design};
  nlohmann::json input = {{"design", design}, {"gradient", nlohmann::json::array()}};
  for (const DesignParameter& p : gradient_) input["gradient"].push_back(PointerOf(p));
  return {study_task::kEvaluateGradient, 1, input.dump(), input};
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

// Delivers a batch's computed outcomes: stored (a transaction per 0.2 s of their computing,
// and one when the batch ends) and handed to whoever waits for them.
class DesignEvaluator::BatchSink final : public TaskSink {
 public:
  BatchSink(DesignEvaluator& evaluator, const std::vector<std::string>& keys,
            const std::vector<size_t>& task_design, const std::function<void(long)>& done,
            long settled)
      : evaluator_(evaluator), keys_(keys), task_design_(task_design), done_(done),
        settled_(settled) {}

  void Deliver(size_t index, TaskOutcome outcome) override {
    DesignOutcome o;
    o.key = keys_[task_design_[index]];
    o.ok = outcome.ok();
    o.reason = std::move(outcome.reason);
    o.wall_time = outcome.wall_time;
    if (o.ok) {
      if (auto* document = std::any_cast<nlohmann::json>(&outcome.local)) {
        o.output = std::move(*document);
      } else {
        o.output = nlohmann::json::parse(outcome.output);
      }
    }
    if (evaluator_.store_) {
      evaluator_.store_->Buffer(o.key, {o.ok, o.reason, o.ok ? outcome.output : std::string(),
                                        o.wall_time});
      buffered_seconds_ += std::max(o.wall_time, 0.0);
    }
    ++evaluator_.computed_;
    {
      std::lock_guard lock(evaluator_.mutex_);
      evaluator_.computed_here_[static_cast<size_t>(evaluator_.DesignIdLocked(o.key))] = true;
    }
    const std::string key = o.key;  // `o` is moved into the call
    evaluator_.Complete(key, std::move(o));
    if (done_) done_(++settled_);
  }

  // Commits once the outcomes buffered since the last commit took kCommitEvery of computing
  // (and Settle once more when the batch ends): a commit per design was 7 % of a sweep's
  // time, and Ctrl-C or kill -9 loses less than that much computing, which the next run
  // repeats. A design that alone took longer is committed as it arrives.
  void Flush() override {
    if (!evaluator_.store_ || buffered_seconds_ < kCommitEvery) return;
    evaluator_.store_->Commit();
    buffered_seconds_ = 0;
  }

 private:
  DesignEvaluator& evaluator_;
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

std::vector<DesignOutcome> DesignEvaluator::Settle(const std::vector<nlohmann::json>& designs,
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
      DesignOutcome o;
      o.ok = stored->ok;
      o.reason = stored->reason;
      o.output = o.ok ? nlohmann::json::parse(stored->output) : nlohmann::json();
      o.wall_time = stored->wall_time;
      o.from_store = true;
      o.key = keys[k];
      Complete(keys[k], std::move(o));
      if (done) done(++settled);
    }
    BatchSink sink(*this, keys, task_design, done, settled);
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
  const nlohmann::json design = DesignAt(values);
  LocalTaskExecutor here(function_, 1);
  return Settle({design}, {KeyOf(design)}, here, nullptr).front();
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
        if (v != row->end() && v->is_number()) {
          e.jacobian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = v->get<double>();
        }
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
  std::vector<long> position = ReservePositions(1, order).front();
  const nlohmann::json design = DesignAt(values);
  LocalTaskExecutor here(function_, 1);
  const DesignOutcome outcome =
      Settle({design}, {KeyOf(design)}, executor_ ? *executor_ : here, nullptr)
          .front();
  std::lock_guard lock(mutex_);
  RecordLocked(outcome, values, std::move(position));
  return Metrics(outcome);
}

std::vector<ProblemEvaluation> DesignEvaluator::EvaluateBatch(
    const std::vector<std::vector<double>>& points, int threads, long first_order,
    const std::function<void(long)>& done) {
  std::vector<std::vector<long>> positions =
      ReservePositions(static_cast<long>(points.size()), first_order);
  // Each distinct design is settled once, for the first point that names it.
  std::vector<size_t> first_of(points.size());
  std::vector<nlohmann::json> designs;
  std::vector<std::string> keys;
  {
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < points.size(); ++i) {
      nlohmann::json design = DesignAt(points[i]);
      std::string key = KeyOf(design);
      const auto [it, inserted] = seen.emplace(key, keys.size());
      if (inserted) {
        designs.push_back(std::move(design));
        keys.push_back(std::move(key));
      }
      first_of[i] = it->second;
    }
  }
  LocalTaskExecutor here(function_, threads);
  const std::vector<DesignOutcome> outcomes =
      Settle(designs, keys, executor_ ? *executor_ : here, done);
  std::vector<ProblemEvaluation> results;
  results.reserve(points.size());
  std::lock_guard lock(mutex_);
  for (size_t i = 0; i < points.size(); ++i) {
    RecordLocked(outcomes[first_of[i]], points[i], std::move(positions[i]));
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
