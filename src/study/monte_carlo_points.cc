#include "study/monte_carlo_points.h"

#include "base/errors.h"
#include "simulation/monte_carlo.h"
#include "spec/design_pointer.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "study/progress.h"
#include "study/study_tasks.h"

namespace halfcar {

namespace {

// The simulation's settings as they enter the results (thread count does not).
nlohmann::json KeyBlock(const StudySpec& spec) {
  nlohmann::json block = spec.monte_carlo_block;
  if (block.is_object()) block.erase("threads");
  return block;
}

// Stores the points' outcomes as they arrive, one transaction per group.
class PointSink final : public TaskSink {
 public:
  PointSink(MonteCarloPoints& out, EvaluationStore& store, const std::vector<std::string>& keys,
            const std::vector<size_t>& task_point, std::vector<TaskOutcome>& failures,
            Progress& progress, long& settled)
      : out_(out), store_(store), keys_(keys), task_point_(task_point), failures_(failures),
        progress_(progress), settled_(settled) {}

  void Deliver(size_t index, TaskOutcome outcome) override {
    const size_t p = task_point_[index];
    if (outcome.ok()) {
      auto* document = std::any_cast<nlohmann::json>(&outcome.local);
      out_.points[p].result = document ? std::move(*document) : nlohmann::json::parse(outcome.output);
      store_.Buffer(keys_[p], {true, "", outcome.output, outcome.wall_time});
      ++out_.computed;
    } else {
      failures_[p] = std::move(outcome);
    }
    progress_.Update(++settled_, 0);
  }

  void Flush() override { store_.Commit(); }

 private:
  MonteCarloPoints& out_;
  EvaluationStore& store_;
  const std::vector<std::string>& keys_;
  const std::vector<size_t>& task_point_;
  std::vector<TaskOutcome>& failures_;
  Progress& progress_;
  long& settled_;
};

}  // namespace

MonteCarloPoints RunMonteCarloPoints(const StudySpec& spec, EvaluationStore& store,
                                     bool want_road_psd, bool progress, TaskExecutor* executor) {
  const MonteCarloFigures& mc = *spec.monte_carlo;
  MonteCarloPoints out;
  const long total = static_cast<long>(mc.x_values.size() * mc.series_values.size());
  Progress report("monte carlo", total, progress);
  std::vector<nlohmann::json> designs;
  std::vector<std::string> keys;
  // A series over the actuator law changes the simulation, not the design: the task's design
  // document then carries {"monte_carlo": {"actuator": ...}} (study_tasks.h).
  const bool actuator = mc.series == kActuatorPointer;
  for (double series : mc.series_values) {
    for (double x : mc.x_values) {
      nlohmann::json block = KeyBlock(spec);
      if (actuator) {
        nlohmann::json design = ApplyDesignValues(spec.design, {mc.x}, {x});
        const std::string& law = mc.series_choices[static_cast<size_t>(series)];
        design["monte_carlo"] = {{"actuator", law}};
        block["actuator"] = law;
        designs.push_back(std::move(design));
      } else {
        designs.push_back(ApplyDesignValues(spec.design, {mc.x, mc.series}, {x, series}));
      }
      keys.push_back("monte_carlo " + CanonicalDesignText({{"design", designs.back()},
                                                           {"monte_carlo", block}}));
      out.points.push_back({x, series, {}});
    }
  }
  // Stored points are taken as they are; the others are simulated as one batch of tasks that
  // can each use a thread per batch of realizations (on this process: as many points side by
  // side as threads while that many are left, the rest side by side with the threads shared
  // out, LocalTaskExecutor; over MPI, as many side by side on a rank as its threads allow).
  const int usable = MonteCarloThreadsUsable(spec.monte_carlo_options);
  long settled = 0;
  std::vector<Task> tasks;
  std::vector<size_t> task_point;
  for (size_t p = 0; p < keys.size(); ++p) {
    if (auto stored = store.Find(keys[p]); stored && stored->ok) {
      out.points[p].result = nlohmann::json::parse(stored->output);
      ++out.from_store;
      report.Update(++settled, 0);
      continue;
    }
    tasks.push_back({study_task::kSimulate, usable, designs[p].dump(), designs[p]});
    task_point.push_back(p);
  }
  std::vector<TaskOutcome> failures(keys.size());
  PointSink sink(out, store, keys, task_point, failures, report, settled);
  LocalTaskExecutor here(MakeStudyTaskFunction(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)),
                                               spec.monte_carlo_options),
                         spec.monte_carlo_options.threads);
  if (!tasks.empty()) (executor ? *executor : here).Run(tasks, sink);
  // As if the points had run in order: the first failure stops the study.
  for (const TaskOutcome& failure : failures) {
    if (failure.failure == TaskFailure::kInput) throw InputError(failure.reason);
    if (failure.failure == TaskFailure::kSolver) throw SolverError(failure.reason);
    if (failure.failure == TaskFailure::kOther) throw std::runtime_error(failure.reason);
  }
  if (want_road_psd && !out.points.empty()) {
    // Realization 0 of the first point again, for its histories: the same draws as in its
    // simulation (seed_seq{seed, 0}).
    const DesignSpec design = ParseDesignSpec(designs.front(), spec.base_dir, {"monte_carlo"});
    const EquivalentLinearSolution linear =
        SolveEquivalentLinearization(design.design, design.linearization);
    out.first.emplace();
    RunRealization(design.design, linear, WithPointSettings(spec.monte_carlo_options, designs.front()),
                   0, &*out.first);
    out.first_design = design.design;
  }
  report.Finish(static_cast<long>(out.points.size()), 0);
  return out;
}

}  // namespace halfcar
