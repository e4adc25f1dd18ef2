#include "study/verification.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "base/number_text.h"
#include "report/evaluation_report.h"
#include "solver/output_table.h"
#include "spec/json_pointer.h"
#include "spec/scenario_metric.h"
#include "study/progress.h"
#include "study/study_tasks.h"

namespace halfcar {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> ToStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }

// The settings as they enter the results (the thread count does not).
nlohmann::json KeyBlock(const StudyVerify& verify) {
  nlohmann::json block = verify.monte_carlo_block.is_object() ? verify.monte_carlo_block
                                                              : nlohmann::json::object();
  block.erase("threads");
  return block;
}

double At(const nlohmann::json& point, const char* tree, const std::string& metric) {
  const auto v = ReadMetric(point.value(tree, nlohmann::json::object()), metric);
  return v ? *v : kNaN;
}

// Stores the simulations as they arrive, one transaction per group.
class VerifySink final : public TaskSink {
 public:
  VerifySink(std::vector<nlohmann::json>& points, std::vector<TaskOutcome>& failures,
             EvaluationStore& store, const std::vector<std::string>& keys,
             const std::vector<size_t>& task_design, Progress& progress, long& settled,
             long& computed)
      : points_(points), failures_(failures), store_(store), keys_(keys), task_design_(task_design),
        progress_(progress), settled_(settled), computed_(computed) {}

  void Deliver(size_t index, TaskOutcome outcome) override {
    const size_t d = task_design_[index];
    if (outcome.ok()) {
      auto* document = std::any_cast<nlohmann::json>(&outcome.local);
      try {
        points_[d] = document ? std::move(*document) : nlohmann::json::parse(outcome.output);
        store_.Buffer(keys_[d], {true, "", outcome.output, outcome.wall_time});
      } catch (const std::exception& e) {
        failures_[d].failure = TaskFailure::kOther;
        failures_[d].reason = std::string("a simulation that does not read back: ") + e.what();
      }
    } else {
      // A failure of the design itself (invalid, diverged) is kept; one of the machinery not.
      if (outcome.failure == TaskFailure::kInput || outcome.failure == TaskFailure::kSolver) {
        store_.Buffer(keys_[d], {false, outcome.reason, "", outcome.wall_time});
      }
      failures_[d] = std::move(outcome);
    }
    ++computed_;  // simulated in this run, whatever came of it
    progress_.Update(++settled_, 0);
  }
  void Flush() override { store_.Commit(); }

 private:
  std::vector<nlohmann::json>& points_;
  std::vector<TaskOutcome>& failures_;
  EvaluationStore& store_;
  const std::vector<std::string>& keys_;
  const std::vector<size_t>& task_design_;
  Progress& progress_;
  long& settled_;
  long& computed_;
};

std::string Digits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

}  // namespace

std::vector<ReportedDesign> ReportedDesigns(const StudySpec& spec, const StudyProblem& problem,
                                            const SweepStudyResult* sweep,
                                            const OptimizeStudyResult* optimize,
                                            const ParetoResult* pareto) {
  std::vector<ReportedDesign> out;
  const size_t n = problem.problem.variables.size();  // with scenarios: the scheduled blocks too
  if (sweep && sweep->best) {
    out.push_back({"best", sweep->best->fixed, sweep->best->values, sweep->best->evaluation, {}});
  }
  if (optimize) {
    for (size_t i = 0; i < optimize->runs.size(); ++i) {
      const OptimizationResult& r = optimize->runs[i];
      if (r.x.size() != static_cast<Eigen::Index>(n)) continue;
      if (optimize->for_each_values.empty()) {
        out.push_back({"optimum", {}, ToStd(r.x), r.best, {}});
      } else {
        const double value = optimize->for_each_values[i];
        out.push_back({spec.for_each->path + " = " + FormatNumber(value), {value}, ToStd(r.x), r.best, {}});
      }
    }
  }
  if (pareto) {
    // pareto.csv's order: along the first objective.
    const std::string& first = spec.objectives[0].metric;
    std::vector<size_t> order(pareto->x.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return problem.Metric(pareto->evaluations[a], first) < problem.Metric(pareto->evaluations[b], first);
    });
    for (size_t k = 0; k < order.size(); ++k) {
      const size_t i = order[k];
      const std::string label = static_cast<int>(i) == pareto->knee ? "knee" : "front " + std::to_string(k + 1);
      out.push_back({label, {}, ToStd(pareto->x[i]), pareto->evaluations[i], {}});
    }
  }
  return out;
}

bool MetricAgrees(const StudyVerify& verify, double reference, double monte_carlo,
                  double standard_error) {
  const double difference = std::abs(monte_carlo - reference);
  return difference <= verify.standard_errors * standard_error ||
         difference <= verify.relative * std::abs(reference);
}

std::string UnjudgedReason(const StudyVerify& verify, const std::string& metric) {
  const std::optional<OutputMatch> match = MatchOutput(metric);
  if (!match) return "";
  const OutputId id = match->declaration->id;
  if (id != OutputId::kExceedanceProbability && id != OutputId::kLiftOffProbability &&
      id != OutputId::kBumpStopHitsPerKm) {
    return "";
  }
  const MonteCarloOptions& o = verify.monte_carlo;
  const double period = o.road.frequencies / o.road.cutoff_frequency, kept = o.duration - o.transient;
  if (period >= kept * (1 - 1e-12)) return "";
  char text[320];
  std::snprintf(text, sizeof text,
                "a rare-event output, not judged: the road repeats every %g s (frequencies / "
                "cutoff_frequency), within the %g s each realization keeps, so its events cluster and "
                "their standard error is unreliable; verify.monte_carlo.frequencies >= %g judges it",
                period, kept, std::ceil(kept * o.road.cutoff_frequency));
  return text;
}

VerificationResult VerifyDesigns(const StudySpec& spec, const StudyVerify& verify,
                                 const DesignEvaluator& evaluator, const StudyProblem& problem,
                                 const std::vector<ReportedDesign>& designs_reported,
                                 EvaluationStore& store, bool progress, TaskExecutor* executor,
                                 int threads) {
  const auto start = std::chrono::steady_clock::now();
  VerificationResult out;
  // With scenarios every reported design once per scenario, "optimum in laden_30_D".
  const StudyDesigns& study_designs = evaluator.designs();
  std::vector<ReportedDesign> expanded;
  if (study_designs.scenario_count() > 0) {
    for (const ReportedDesign& d : designs_reported) {
      for (int k = 0; k < study_designs.scenario_count(); ++k) {
        ReportedDesign one = d;
        one.label += " in " + study_designs.scenario(k).name;
        one.scenario = k;
        expanded.push_back(std::move(one));
      }
    }
  }
  const std::vector<ReportedDesign>& designs =
      study_designs.scenario_count() > 0 ? expanded : designs_reported;
  Progress report("verify", static_cast<long>(designs.size()), progress, "simulations");
  const nlohmann::json key_block = KeyBlock(verify);
  nlohmann::json task_block = verify.monte_carlo_block.is_object() ? verify.monte_carlo_block
                                                                   : nlohmann::json::object();
  const size_t n = designs.size();
  std::vector<nlohmann::json> documents(n), points(n);
  std::vector<std::string> keys(n);
  std::vector<bool> stored(n, false);
  std::vector<TaskOutcome> failures(n);
  // A design that cannot be put together or read back is a failed row, not the study's end.
  const auto fail = [&](size_t d, std::string reason) {
    failures[d].failure = TaskFailure::kOther;
    failures[d].reason = std::move(reason);
  };
  for (size_t d = 0; d < n; ++d) {
    try {
      nlohmann::json document = designs[d].scenario >= 0
                                    ? evaluator.ScenarioDesignAt(designs[d].values, designs[d].scenario)
                                    : evaluator.DesignAt(designs[d].values, designs[d].fixed);
      keys[d] = "verify " + CanonicalDesignText({{"design", document}, {"monte_carlo", key_block}});
      document["monte_carlo"] = task_block;
      documents[d] = std::move(document);
    } catch (const std::exception& e) {
      fail(d, std::string("the design cannot be made: ") + e.what());
    }
  }
  long settled = 0;
  std::vector<Task> tasks;
  std::vector<size_t> task_design;
  // The first design of each key is simulated; the others take its outcome.
  std::map<std::string, size_t> first_of;
  std::vector<size_t> same_as(n);
  const int usable = MonteCarloThreadsUsable(verify.monte_carlo);
  for (size_t d = 0; d < n; ++d) {
    same_as[d] = d;
    if (keys[d].empty()) {
      report.Update(++settled, 0);
      continue;
    }
    if (const auto [it, fresh] = first_of.emplace(keys[d], d); !fresh) {
      same_as[d] = it->second;
      continue;
    }
    if (auto record = store.Find(keys[d])) {
      // Failures that depend only on the design (an invalid design, a diverged realization) are
      // kept too: a rerun does not simulate them again.
      stored[d] = true;
      ++out.from_store;
      report.Update(++settled, 0);
      if (!record->ok) {
        fail(d, record->reason);
        continue;
      }
      try {
        points[d] = nlohmann::json::parse(record->output);
      } catch (const std::exception& e) {
        fail(d, std::string("a stored simulation that does not read back: ") + e.what());
      }
      continue;
    }
    tasks.push_back({study_task::kVerify, usable, documents[d].dump(), documents[d]});
    task_design.push_back(d);
  }
  VerifySink sink(points, failures, store, keys, task_design, report, settled, out.computed);
  if (!tasks.empty()) {
    if (executor) {
      executor->Run(tasks, sink);
    } else {
      LocalTaskExecutor here(MakeStudyTaskFunction(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)),
                                                   verify.monte_carlo),
                             threads);
      here.Run(tasks, sink);
    }
  }
  for (size_t d = 0; d < n; ++d) {
    if (same_as[d] == d) continue;
    points[d] = points[same_as[d]];
    failures[d] = failures[same_as[d]];
    stored[d] = stored[same_as[d]];
    report.Update(++settled, 0);
  }
  report.Finish(static_cast<long>(n), 0);

  for (size_t d = 0; d < n; ++d) {
    DesignVerification v;
    v.design = designs[d];
    v.from_store = stored[d];
    const nlohmann::json& p = points[d];
    v.ok = p.is_object();
    if (!v.ok) v.reason = failures[d].reason.empty() ? "not simulated" : failures[d].reason;
    if (v.ok) {
      v.realizations = p.value("realizations", 0L);
      v.wall_time = p.value("wall_time", 0.0);
    }
    v.agrees = v.ok;
    for (size_t k = 0; k < verify.metrics.size(); ++k) {
      const std::string& metric = verify.metrics[k];
      const double bias = k < v.design.bias.size() ? v.design.bias[k] : 0.0;
      MetricCheck c{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, std::nullopt};
      const bool have = v.design.evaluation.ok;
      // A scenario's equivalent-linear value is that scenario's column.
      const std::string column =
          v.design.scenario >= 0 ? ScenarioMetric(study_designs.scenario(v.design.scenario).name, metric) : metric;
      c.equivalent_linear = have ? problem.Metric(v.design.evaluation, column)
                                 : v.ok ? At(p, "equivalent_linear", metric) : kNaN;
      if (v.ok) {
        c.band_limited_linear = At(p, "band_limited_linear", metric);
        c.monte_carlo = At(p, "monte_carlo", metric);
        c.standard_error = At(p, "monte_carlo_stderr", metric);
        c.nonlinear_estimate = c.equivalent_linear + (c.monte_carlo - c.band_limited_linear);
        if (c.band_limited_linear != 0 && std::isfinite(c.band_limited_linear) && std::isfinite(c.monte_carlo)) {
          c.deviation = c.monte_carlo / c.band_limited_linear - 1;
        }
        if (UnjudgedReason(verify, metric).empty()) {
          const bool mc = std::isfinite(c.monte_carlo), band = std::isfinite(c.band_limited_linear);
          if (mc && band) {
            c.agrees = MetricAgrees(verify, c.band_limited_linear + bias, c.monte_carlo,
                                    std::isfinite(c.standard_error) ? c.standard_error : 0.0);
          } else if (mc != band) {
            c.agrees = false;  // one of the two has a value the other lacks
          }
          if (c.agrees) {
            v.judged = true;
            v.agrees = v.agrees && *c.agrees;
          }
        }
      }
      v.metrics.push_back(c);
    }
    v.agrees = v.agrees && v.judged;
    out.designs.push_back(std::move(v));
  }
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<std::string> VerificationWarnings(const StudyVerify& verify,
                                              const VerificationResult& result) {
  std::vector<std::string> out;
  std::string unjudged, why;
  for (const std::string& m : verify.metrics) {
    if (const std::string reason = UnjudgedReason(verify, m); !reason.empty()) {
      unjudged += (unjudged.empty() ? "" : ", ") + m;
      why = reason.substr(reason.find(':') + 2);
    }
  }
  if (!unjudged.empty() && !result.designs.empty()) {
    out.push_back("verification: " + unjudged + " not judged: " + why);
  }
  for (const DesignVerification& v : result.designs) {
    if (!v.ok) {
      out.push_back("verification: " + v.design.label + ": the Monte Carlo simulation failed: " + v.reason);
      continue;
    }
    if (v.agrees || !v.judged) continue;  // the unjudged: the line above
    std::string text;
    int off = 0;
    for (size_t k = 0; k < verify.metrics.size(); ++k) {
      const MetricCheck& c = v.metrics[k];
      if (!c.agrees || *c.agrees) continue;
      ++off;
      const std::string unit = MetricUnit(verify.metrics[k]);
      const std::string u = unit.empty() || unit == "-" ? "" : " " + unit;
      // What it was judged against: the band-limited linear value, plus a corrected design's bias.
      const double bias = k < v.design.bias.size() ? v.design.bias[k] : 0.0;
      const double reference = c.band_limited_linear + bias;
      char deviation[64];
      std::snprintf(deviation, sizeof deviation, "%+.3g %%, %.3g s.e.",
                    reference != 0 ? 100 * (c.monte_carlo / reference - 1) : kNaN,
                    c.standard_error > 0 ? (c.monte_carlo - reference) / c.standard_error : kNaN);
      text += (text.empty() ? "" : "; ") + verify.metrics[k] + " simulated " + Digits(c.monte_carlo) +
              " ± " + Digits(c.standard_error) + u + " against " + Digits(reference) + u +
              (bias != 0 ? " predicted (linear on the same road plus the correction's bias " + Digits(bias) + u + ")"
                         : " linear on the same road") +
              " (" + deviation + "; equivalent-linear " + Digits(c.equivalent_linear) + u +
              ", nonlinear estimate " + Digits(c.nonlinear_estimate) + u + ")";
    }
    char rule[96];
    std::snprintf(rule, sizeof rule, "beyond both %g standard errors and %g %%", verify.standard_errors,
                  100 * verify.relative);
    out.push_back("verification: " + v.design.label + ": the nonlinear car disagrees with the "
                  "equivalent linearization in " + std::to_string(off) + " of " +
                  std::to_string(verify.metrics.size()) + " metrics (" + rule + "): " + text);
  }
  return out;
}

}  // namespace halfcar
