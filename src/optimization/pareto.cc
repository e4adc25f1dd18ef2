// ComputeParetoFront (optimizer.h): epsilon-constraint and weighted-sum sweeps over single
// objective runs, and NSGA-II (nsga2_backend.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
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

// Bookkeeping over the single-objective runs of a sweep.
class ParetoSweep {
 public:
  ParetoSweep(const Problem& problem, const ParetoOptions& options, ProgressCallback progress)
      : problem_(problem),
        options_(options),
        progress_(std::move(progress)),
        inequalities_(internal::MakeInequalities(problem)) {}

  // Runs Optimize on `sub` (same variables, metrics a superset of the problem's, leading
  // entries identical) and keeps its best design if feasible for the original problem.
  const internal::DesignPoint* Solve(const Problem& sub, const Eigen::VectorXd& start_unit,
                         const std::string& label) {
    const int offset = evaluations_;
    ProgressCallback forward;
    if (progress_) {
      forward = [this, offset](int e, double best, bool feasible) {
        progress_(offset + e, best, feasible);
      };
    }
    const OptimizationResult result = Optimize(sub, options_.optimizer, start_unit, forward);
    evaluations_ += result.evaluations;
    failed_ += result.failed_evaluations;
    ++runs_;
    if (options_.optimizer.verbose) {
      std::cerr << ToString(options_.method) << " " << label << ": " << result.termination << ", "
                << result.evaluations << " evaluations; " << result.message << "\n";
    }
    // Only converged runs: a stalled one's design is feasible but may lie off the front.
    if (!result.success) return nullptr;
    internal::DesignPoint candidate{result.x, result.best};
    candidate.evaluation.metrics.conservativeResize(
        static_cast<Eigen::Index>(problem_.metric_names.size()));
    if (internal::MaxViolation(inequalities_, candidate.evaluation.metrics) >
        options_.optimizer.constraint_tolerance) {
      return nullptr;
    }
    candidates_.push_back(std::move(candidate));
    return &candidates_.back();
  }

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
  int evaluations_ = 0, failed_ = 0, runs_ = 0;
};

Eigen::VectorXd InitialUnit(const Problem& problem) {
  Eigen::VectorXd x(problem.variables.size());
  for (size_t i = 0; i < problem.variables.size(); ++i) x[i] = problem.variables[i].initial;
  return ToUnit(problem, x);
}

// Single-objective minima of each objective and the payoff table
// payoff(k, j) = objective j (minimize sense) at the minimum of objective k.
struct Anchors {
  std::vector<internal::DesignPoint> designs;
  Eigen::MatrixXd payoff;
  Eigen::VectorXd ideal, nadir;
};

bool FindAnchors(const Problem& problem, ParetoSweep& sweep, Anchors& anchors, std::string& error) {
  const int count = static_cast<int>(problem.objectives.size());
  anchors.payoff.resize(count, count);
  for (int k = 0; k < count; ++k) {
    Problem single = problem;
    single.objectives = {problem.objectives[k]};
    const internal::DesignPoint* anchor = sweep.Solve(single, InitialUnit(problem), "anchor " +
                                          problem.metric_names[problem.objectives[k].metric]);
    if (anchor == nullptr) {
      error = "the single-objective run on " +
              problem.metric_names[problem.objectives[k].metric] +
              " found no feasible design";
      return false;
    }
    anchors.designs.push_back(*anchor);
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

void EpsilonConstraintSweep(const Problem& problem, const ParetoOptions& options,
                            const Anchors& anchors, ParetoSweep& sweep) {
  const int count = static_cast<int>(problem.objectives.size());
  Problem sub = problem;
  sub.objectives = {problem.objectives[0]};
  Eigen::VectorXd start = ToUnit(problem, anchors.designs[0].x);
  auto solve = [&](std::vector<double> levels, const std::string& label) {
    sub.constraints = problem.constraints;
    for (int k = 1; k < count; ++k) {
      sub.constraints.push_back(EpsilonConstraint(problem, anchors, k, levels[k - 1]));
    }
    // Warm start from the neighbouring point's solution; a cold start from the initial
    // design if that run does not converge.
    const internal::DesignPoint* found = sweep.Solve(sub, start, label);
    if (found == nullptr) found = sweep.Solve(sub, InitialUnit(problem), label + " (cold)");
    if (found != nullptr) start = ToUnit(problem, found->x);
  };
  if (count == 2) {
    // Levels between the second objective at the first anchor and its own minimum; the
    // two ends are the anchors themselves.
    const double high = anchors.payoff(0, 1), low = anchors.ideal[1];
    for (int i = 1; i + 1 < options.points; ++i) {
      const double t = static_cast<double>(i) / (options.points - 1);
      solve({high + t * (low - high)}, "point " + std::to_string(i));
    }
    return;
  }
  // Three objectives: an m x m grid of levels between ideal and nadir, walked in snake order
  // so that each point starts from a neighbour.
  const int m = std::max(2, static_cast<int>(std::lround(std::sqrt(options.points))));
  for (int i = 0; i < m; ++i) {
    for (int jj = 0; jj < m; ++jj) {
      const int j = i % 2 == 0 ? jj : m - 1 - jj;
      const double t1 = static_cast<double>(i) / (m - 1), t2 = static_cast<double>(j) / (m - 1);
      solve({anchors.nadir[1] + t1 * (anchors.ideal[1] - anchors.nadir[1]),
             anchors.nadir[2] + t2 * (anchors.ideal[2] - anchors.nadir[2])},
            "point " + std::to_string(i * m + jj + 1));
    }
  }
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
      for (int jj = 0; jj <= h - i; ++jj) {
        const int j = i % 2 == 0 ? jj : h - i - jj;
        const Eigen::Vector3d w(i, j, h - i - j);
        if ((w.array() == h).any()) continue;  // vertices are the anchors
        weights.push_back(w / h);
      }
    }
  }
  const Eigen::Index metric_count = static_cast<Eigen::Index>(problem.metric_names.size());
  Eigen::VectorXd range(count);
  for (int k = 0; k < count; ++k) range[k] = Range(anchors, k);
  Eigen::VectorXd start = ToUnit(problem, anchors.designs[0].x);
  for (size_t w = 0; w < weights.size(); ++w) {
    // The normalized weighted sum as one extra metric after the problem's own.
    Problem sub = problem;
    sub.metric_names.push_back("weighted_sum");
    sub.objectives = {Objective{static_cast<int>(metric_count), false}};
    const Eigen::VectorXd weight = weights[w];
    sub.evaluate = [&problem, weight, range, &anchors, metric_count](const Eigen::VectorXd& x) {
      ProblemEvaluation evaluation = internal::SafeEvaluate(problem, x);
      if (!evaluation.ok) return evaluation;
      const Eigen::VectorXd values = internal::MinimizeSenseObjectives(problem, evaluation.metrics);
      evaluation.metrics.conservativeResize(metric_count + 1);
      evaluation.metrics[metric_count] =
          weight.dot((values - anchors.ideal).cwiseQuotient(range));
      return evaluation;
    };
    const std::string label = "weight " + std::to_string(w + 1);
    const internal::DesignPoint* found = sweep.Solve(sub, start, label);
    if (found == nullptr) found = sweep.Solve(sub, InitialUnit(problem), label + " (cold)");
    if (found != nullptr) start = ToUnit(problem, found->x);
  }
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
