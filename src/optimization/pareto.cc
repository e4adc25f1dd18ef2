// ComputeParetoFront (optimizer.h): epsilon-constraint and weighted-sum sweeps over single
// objective runs, and NSGA-II (nsga2_backend.h).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "base/errors.h"
#include "base/number_rule.h"
#include "optimization/evaluation_tracker.h"
#include "optimization/nsga2_backend.h"
#include "optimization/optimizer.h"
#include "optimization/pareto_front.h"

namespace halfcar {
namespace {

void CheckParetoProblem(const Problem& problem, const ParetoOptions& options) {
  if (std::string why; !options.IsValid(&why)) {
    throw std::invalid_argument("ParetoOptions: " + why);
  }
  std::ostringstream message;
  const size_t objectives = problem.objectives.size();
  if (objectives < 2 || objectives > 3) {
    message << "a Pareto front needs 2 or 3 objectives, the problem has " << objectives;
  } else if (options.reference_point.size() != 0 &&
             options.reference_point.size() != static_cast<Eigen::Index>(objectives)) {
    message << "reference point has " << options.reference_point.size() << " entries, the "
            << "problem has " << objectives << " objectives";
  }
  if (!message.str().empty()) throw InputError(message.str());
}

// Bookkeeping over the single-objective runs of a sweep. Solve is thread-safe: the runs of
// one phase (the anchors, the points) are independent and may run side by side
// (Problem::run_independent); their candidates are added in run order afterwards.
class ParetoSweep {
 public:
  ParetoSweep(const Problem& problem, const ParetoOptions& options, ProgressCallback progress)
      : problem_(problem),
        options_(options),
        progress_(std::move(progress)),
        inequalities_(internal::MakeInequalities(problem)) {}

  // Runs Optimize on `sub` (same variables, metrics a superset of the problem's, leading
  // entries identical); its best design if the run converged and it is feasible for the
  // original problem.
  std::optional<internal::DesignPoint> Solve(const Problem& sub, const Eigen::VectorXd& start_unit,
                                             const std::string& label) {
    ProgressCallback forward;
    if (progress_) {
      // Progress counts the evaluations of all runs, including those running alongside.
      forward = [this, last = 0](int e, double best, bool feasible) mutable {
        const int total = progress_evaluations_ += e - last;
        last = e;
        progress_(total, best, feasible);
      };
    }
    const OptimizationResult result = Optimize(sub, options_.optimizer, start_unit, forward);
    evaluations_ += result.evaluations;
    failed_ += result.failed_evaluations;
    ++runs_;
    if (options_.optimizer.verbose) {
      std::lock_guard lock(output_mutex_);
      std::cerr << ToString(options_.method) << " " << label << ": " << result.termination << ", "
                << result.evaluations << " evaluations; " << result.message << "\n";
    }
    // Only converged runs: a stalled one's design is feasible but may lie off the front.
    if (!result.success) return std::nullopt;
    internal::DesignPoint candidate{result.x, result.best};
    candidate.evaluation.metrics.conservativeResize(
        static_cast<Eigen::Index>(problem_.metric_names.size()));
    if (internal::MaxViolation(inequalities_, candidate.evaluation.metrics) >
        options_.optimizer.constraint_tolerance) {
      return std::nullopt;
    }
    return candidate;
  }

  // Solve from `start`, and once more from the initial design if that does not converge.
  std::optional<internal::DesignPoint> SolveOrRetryCold(const Problem& sub,
                                                        const Eigen::VectorXd& start,
                                                        const std::string& label);

  void Add(internal::DesignPoint candidate) { candidates_.push_back(std::move(candidate)); }
  void CountEvaluations(int evaluations, int failed) {
    evaluations_ += evaluations;
    failed_ += failed;
  }

  const std::vector<internal::DesignPoint>& candidates() const { return candidates_; }
  int evaluations() const { return evaluations_; }
  int failed() const { return failed_; }
  int runs() const { return runs_; }

 private:
  const Problem& problem_;
  const ParetoOptions& options_;
  ProgressCallback progress_;
  std::vector<internal::ScaledInequality> inequalities_;
  std::vector<internal::DesignPoint> candidates_;
  std::atomic<int> evaluations_{0}, failed_{0}, runs_{0}, progress_evaluations_{0};
  std::mutex output_mutex_;
};

Eigen::VectorXd InitialUnit(const Problem& problem) {
  Eigen::VectorXd x(problem.variables.size());
  for (size_t i = 0; i < problem.variables.size(); ++i) x[i] = problem.variables[i].initial;
  return ToUnit(problem, x);
}

std::optional<internal::DesignPoint> ParetoSweep::SolveOrRetryCold(const Problem& sub,
                                                                   const Eigen::VectorXd& start,
                                                                   const std::string& label) {
  if (auto found = Solve(sub, start, label)) return found;
  return Solve(sub, InitialUnit(problem_), label + " (cold)");
}

// Single-objective minima of each objective and the payoff table
// payoff(k, j) = objective j (minimize sense) at the minimum of objective k.
struct Anchors {
  std::vector<internal::DesignPoint> designs;
  Eigen::MatrixXd payoff;
  Eigen::VectorXd ideal, nadir;
  std::vector<Eigen::VectorXd> units;  // the anchors' designs in unit coordinates
};

bool FindAnchors(const Problem& problem, ParetoSweep& sweep, Anchors& anchors, std::string& error) {
  const int count = static_cast<int>(problem.objectives.size());
  // Independent runs from the initial design, one per objective.
  std::vector<std::optional<internal::DesignPoint>> found(static_cast<size_t>(count));
  RunIndependent(problem, count, [&](int k) {
    Problem single = problem;
    single.objectives = {problem.objectives[k]};
    found[static_cast<size_t>(k)] = sweep.Solve(
        single, InitialUnit(problem), "anchor " + problem.metric_names[problem.objectives[k].metric]);
  });
  anchors.payoff.resize(count, count);
  for (int k = 0; k < count; ++k) {
    if (found[static_cast<size_t>(k)]) sweep.Add(*found[static_cast<size_t>(k)]);
  }
  for (int k = 0; k < count; ++k) {
    const auto& anchor = found[static_cast<size_t>(k)];
    if (!anchor) {
      error = "the single-objective run on " +
              problem.metric_names[problem.objectives[k].metric] +
              " found no feasible design";
      return false;
    }
    anchors.designs.push_back(*anchor);
    anchors.units.push_back(ToUnit(problem, anchor->x));
    anchors.payoff.row(k) = internal::MinimizeSenseObjectives(problem, anchor->evaluation.metrics);
  }
  anchors.ideal = anchors.payoff.diagonal();
  anchors.nadir = anchors.payoff.colwise().maxCoeff().transpose();
  return true;
}

double Range(const Anchors& anchors, int k) {
  const double range = anchors.nadir[k] - anchors.ideal[k];
  return range > 0 ? range : std::max(std::abs(anchors.ideal[k]), 1.0);
}

// Bounds objective k (minimize sense) by `level` as a constraint on its metric.
Constraint EpsilonConstraint(const Problem& problem, const Anchors& anchors, int k,
                             double level) {
  const Objective& objective = problem.objectives[k];
  Constraint constraint;
  constraint.metric = objective.metric;
  if (objective.maximize) {
    constraint.min = -level;
  } else {
    constraint.max = level;
  }
  constraint.scale = Range(anchors, k);
  return constraint;
}

// A sub-problem's start: the anchors' designs (unit coordinates) mixed with `weights`
// (summing to 1).
Eigen::VectorXd MixedStart(const Anchors& anchors, const Eigen::VectorXd& weights) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(anchors.units.front().size());
  for (Eigen::Index k = 0; k < weights.size(); ++k) u += weights[k] * anchors.units[k];
  return u.cwiseMax(0.0).cwiseMin(1.0);
}

// The sub-problems of a sweep: `count` of them, sub-problem i built by make(i), labelled
// label(i), its anchor mix mix(i) (where it lies between the anchors).
struct SweepPoints {
  int count = 0;
  std::function<Problem(int)> make;
  std::function<Eigen::VectorXd(int)> mix;
  std::function<std::string(int)> label;
};

// Two objectives: the order in which the points 1 ... n of a line whose ends 0 and n + 1 are
// the anchors are solved. Wave by wave, each point halves an interval whose ends earlier
// waves (or the anchors) solved, and starts from the nearer end's solution (the lower on a
// tie). Within a wave the points are independent; the schedule depends on n alone, so the
// front is the same however the runs are spread.
struct Bisection {
  int point;        // 1 ... n
  int near, far;    // the interval's ends, nearer first
};
std::vector<std::vector<Bisection>> BisectionWaves(int n) {
  std::vector<std::vector<Bisection>> waves;
  std::vector<std::pair<int, int>> intervals = {{0, n + 1}};
  while (!intervals.empty()) {
    std::vector<Bisection> wave;
    std::vector<std::pair<int, int>> next;
    for (const auto& [lo, hi] : intervals) {
      if (hi - lo < 2) continue;
      const int mid = lo + (hi - lo) / 2;
      wave.push_back(mid - lo <= hi - mid ? Bisection{mid, lo, hi} : Bisection{mid, hi, lo});
      next.push_back({lo, mid});
      next.push_back({mid, hi});
    }
    if (!wave.empty()) waves.push_back(std::move(wave));
    intervals = std::move(next);
  }
  return waves;
}

// Solves every point of the sweep and adds the candidates in point order. Two objectives:
// by bisection waves, warm-started from solved neighbours; three: all at once, each from
// its anchor mix. A run that does not converge is retried from the initial design.
void SolveSweep(const Problem& problem, const Anchors& anchors, ParetoSweep& sweep,
                const SweepPoints& points) {
  std::vector<std::optional<internal::DesignPoint>> found(static_cast<size_t>(points.count));
  auto solve = [&](int i, const Eigen::VectorXd& start) {
    found[static_cast<size_t>(i)] = sweep.SolveOrRetryCold(points.make(i), start, points.label(i));
  };
  if (problem.objectives.size() == 2) {
    // Solutions along the line: the anchors at its ends, the points as they are found.
    std::vector<std::optional<Eigen::VectorXd>> line(static_cast<size_t>(points.count) + 2);
    line.front() = anchors.units[0];
    line.back() = anchors.units[1];
    for (const std::vector<Bisection>& wave : BisectionWaves(points.count)) {
      RunIndependent(problem, static_cast<int>(wave.size()), [&](int k) {
        const Bisection& b = wave[static_cast<size_t>(k)];
        const auto& near = line[static_cast<size_t>(b.near)];
        const auto& far = line[static_cast<size_t>(b.far)];
        solve(b.point - 1, near ? *near : far ? *far : MixedStart(anchors, points.mix(b.point - 1)));
      });
      for (const Bisection& b : wave) {
        if (const auto& f = found[static_cast<size_t>(b.point) - 1]) {
          line[static_cast<size_t>(b.point)] = ToUnit(problem, f->x);
        }
      }
    }
  } else {
    RunIndependent(problem, points.count, [&](int i) { solve(i, MixedStart(anchors, points.mix(i))); });
  }
  for (auto& candidate : found) {
    if (candidate) sweep.Add(std::move(*candidate));
  }
}

void EpsilonConstraintSweep(const Problem& problem, const ParetoOptions& options,
                            const Anchors& anchors, ParetoSweep& sweep) {
  const int count = static_cast<int>(problem.objectives.size());
  // Per point: the levels of objectives 2 (and 3), and how far they have moved from the
  // first anchor towards the others.
  std::vector<std::vector<double>> levels;
  std::vector<Eigen::VectorXd> mixes;
  if (count == 2) {
    // Levels between the second objective at the first anchor and its own minimum; the
    // two ends are the anchors themselves.
    const double high = anchors.payoff(0, 1), low = anchors.ideal[1];
    for (int i = 1; i + 1 < options.points; ++i) {
      const double t = static_cast<double>(i) / (options.points - 1);
      levels.push_back({high + t * (low - high)});
      mixes.push_back(Eigen::Vector2d(1 - t, t));
    }
  } else {
    // Three objectives: an m x m grid of levels between ideal and nadir.
    const int m = std::max(2, static_cast<int>(std::lround(std::sqrt(options.points))));
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) {
        const double t1 = static_cast<double>(i) / (m - 1), t2 = static_cast<double>(j) / (m - 1);
        const double scale = std::max(1.0, t1 + t2);
        levels.push_back({anchors.nadir[1] + t1 * (anchors.ideal[1] - anchors.nadir[1]),
                          anchors.nadir[2] + t2 * (anchors.ideal[2] - anchors.nadir[2])});
        mixes.push_back(Eigen::Vector3d(1 - (t1 + t2) / scale, t1 / scale, t2 / scale));
      }
    }
  }
  SweepPoints points;
  points.count = static_cast<int>(levels.size());
  points.make = [&](int i) {
    Problem sub = problem;
    sub.objectives = {problem.objectives[0]};
    for (int k = 1; k < count; ++k) {
      const Constraint c = EpsilonConstraint(problem, anchors, k, levels[static_cast<size_t>(i)][k - 1]);
      // A bound on a max is a bound on each of its metrics (and smooth).
      const std::vector<int>& of = problem.objectives[static_cast<size_t>(k)].epigraph_of;
      if (of.empty()) sub.constraints.push_back(c);
      for (int metric : of) {
        Constraint each = c;
        each.metric = metric;
        sub.constraints.push_back(each);
      }
    }
    return sub;
  };
  points.mix = [&](int i) { return mixes[static_cast<size_t>(i)]; };
  points.label = [](int i) { return "point " + std::to_string(i + 1); };
  SolveSweep(problem, anchors, sweep, points);
}

void WeightedSumSweep(const Problem& problem, const ParetoOptions& options,
                      const Anchors& anchors, ParetoSweep& sweep) {
  const int count = static_cast<int>(problem.objectives.size());
  std::vector<Eigen::VectorXd> weights;
  if (count == 2) {
    for (int i = 1; i + 1 < options.points; ++i) {
      const double t = static_cast<double>(i) / (options.points - 1);
      weights.push_back(Eigen::Vector2d(1 - t, t));
    }
  } else {
    int h = 1;
    while ((h + 1) * (h + 2) / 2 < options.points) ++h;
    for (int i = 0; i <= h; ++i) {
      for (int j = 0; j <= h - i; ++j) {
        const Eigen::Vector3d w(i, j, h - i - j);
        if ((w.array() == h).any()) continue;  // vertices are the anchors
        weights.push_back(w / h);
      }
    }
  }
  const Eigen::Index metric_count = static_cast<Eigen::Index>(problem.metric_names.size());
  Eigen::VectorXd range(count);
  for (int k = 0; k < count; ++k) range[k] = Range(anchors, k);
  SweepPoints points;
  points.count = static_cast<int>(weights.size());
  points.make = [&](int w) {
    // The normalized weighted sum as one extra metric after the problem's own.
    const Eigen::VectorXd weight = weights[static_cast<size_t>(w)];
    auto with_sum = [&problem, weight, range, &anchors, metric_count](ProblemEvaluation evaluation) {
      evaluation = internal::CheckedEvaluation(problem, std::move(evaluation));
      if (!evaluation.ok) return evaluation;
      const Eigen::VectorXd values = internal::MinimizeSenseObjectives(problem, evaluation.metrics);
      evaluation.metrics.conservativeResize(metric_count + 1);
      evaluation.metrics[metric_count] =
          weight.dot((values - anchors.ideal).cwiseQuotient(range));
      return evaluation;
    };
    Problem sub = problem;
    sub.metric_names.push_back("weighted_sum");
    sub.objectives = {Objective{static_cast<int>(metric_count), false, {}}};
    sub.evaluate = [&problem, with_sum](const Eigen::VectorXd& x) {
      return with_sum(internal::SafeEvaluate(problem, x));
    };
    // Batches (finite-difference points) too, so that they carry the extra metric.
    sub.evaluate_batch = [&problem, with_sum](const std::vector<Eigen::VectorXd>& xs) {
      std::vector<ProblemEvaluation> results = EvaluateBatch(problem, xs);
      for (ProblemEvaluation& e : results) e = with_sum(std::move(e));
      return results;
    };
    return sub;
  };
  points.mix = [&](int w) { return weights[static_cast<size_t>(w)]; };
  points.label = [](int w) { return "weight " + std::to_string(w + 1); };
  SolveSweep(problem, anchors, sweep, points);
}

}  // namespace

const char* ToString(ParetoMethod method) {
  switch (method) {
    case ParetoMethod::kEpsilonConstraint: return "epsilon_constraint";
    case ParetoMethod::kWeightedSum: return "weighted_sum";
    case ParetoMethod::kNsga2: return "nsga2";
  }
  return "?";
}

bool ParetoOptions::IsValid(std::string* why) const {
  if (!CheckSetting("points", points, NumberRule::Count(2, 10000), why) ||
      !CheckSetting("seed", seed, NumberRule::Count(0, 2147483647), why) ||
      !CheckSetting("generations", generations, NumberRule::Count(1, 100000), why)) {
    return false;
  }
  if (std::string inner; !optimizer.IsValid(&inner)) return Invalid(why, "optimizer/" + inner);
  return true;
}

void RequireParetoMethod(const ParetoOptions& options) {
  if (options.method == ParetoMethod::kNsga2) {
    internal::RequireNsga2Plugin();
  } else {
    RequireOptimizer(options.optimizer);
  }
}

ParetoResult ComputeParetoFront(const Problem& problem, const ParetoOptions& options,
                                ProgressCallback progress) {
  if (const std::string error = CheckProblem(problem); !error.empty()) throw InputError(error);
  CheckParetoProblem(problem, options);
  const auto clock_start = std::chrono::steady_clock::now();
  ParetoResult result;
  ParetoSweep sweep(problem, options, progress);
  if (options.method == ParetoMethod::kNsga2) {
    internal::Nsga2Outcome nsga2 = internal::RunNsga2(problem, options, progress);
    for (internal::DesignPoint& point : nsga2.feasible) sweep.Add(std::move(point));
    sweep.CountEvaluations(nsga2.evaluations, nsga2.failed);
  } else {
    Anchors anchors;
    std::string error;
    if (!FindAnchors(problem, sweep, anchors, error)) {
      result.message = std::string(ToString(options.method)) + ": " + error;
    } else if (options.method == ParetoMethod::kEpsilonConstraint) {
      EpsilonConstraintSweep(problem, options, anchors, sweep);
    } else {
      WeightedSumSweep(problem, options, anchors, sweep);
    }
  }
  result.evaluations_used = sweep.evaluations();
  result.failed_evaluations = sweep.failed();

  std::vector<Eigen::VectorXd> values;
  for (const internal::DesignPoint& c : sweep.candidates()) {
    values.push_back(internal::MinimizeSenseObjectives(problem, c.evaluation.metrics));
  }
  const std::vector<int> front = NonDominatedSorted(values);
  std::vector<Eigen::VectorXd> front_values;
  Eigen::VectorXd sign(problem.objectives.size());
  for (size_t k = 0; k < problem.objectives.size(); ++k) {
    sign[k] = problem.objectives[k].maximize ? -1.0 : 1.0;
  }
  for (int i : front) {
    result.x.push_back(sweep.candidates()[i].x);
    result.evaluations.push_back(sweep.candidates()[i].evaluation);
    result.objectives.push_back(values[i].cwiseProduct(sign));
    front_values.push_back(values[i]);
  }
  if (!front_values.empty()) {
    const Eigen::VectorXd reference = options.reference_point.size() != 0
                                          ? Eigen::VectorXd(options.reference_point.cwiseProduct(sign))
                                          : DefaultReferencePoint(front_values);
    result.reference_point = reference.cwiseProduct(sign);
    result.hypervolume = Hypervolume(front_values, reference);
    result.knee = KneeIndex(front_values);
  }
  result.success = front_values.size() >= 2;
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (result.message.empty()) {
    std::ostringstream message;
    message << ToString(options.method) << ": " << front_values.size()
            << " non-dominated designs";
    if (options.method != ParetoMethod::kNsga2) message << " from " << sweep.runs() << " runs";
    message << ", " << result.evaluations_used << " evaluations (" << result.failed_evaluations
            << " failed), hypervolume " << result.hypervolume;
    if (!result.success) message << "; fewer than 2 designs: no front";
    result.message = message.str();
  }
  return result;
}

}  // namespace halfcar
