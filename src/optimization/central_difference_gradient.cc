// MakeCentralDifferenceGradient (optimizer.h): finite differences in unit coordinates; and
// MakeSuppliedGradient: the problem's own Jacobian through the chain rule.
#include <algorithm>
#include <stdexcept>
#include <thread>
#include <vector>

#include "optimization/optimizer.h"

namespace halfcar {
namespace {

// Per variable, either the central formula (f(u+h) - f(u-h)) / 2h or, within h of a bound,
// the second-order one-sided one (-3 f(u) + 4 f(u±h) - f(u±2h)) / (±2h): both O(h^2), so the
// accuracy does not drop where optima often sit (on a bound).
class CentralDifferenceGradient final : public GradientProvider {
 public:
  CentralDifferenceGradient(int threads, double step) : threads_(threads), step_(step) {
    if (!(step > 0 && step < 0.25)) {
      throw std::invalid_argument("finite-difference step must be in (0, 0.25)");
    }
    if (threads_ <= 0) threads_ = std::max(1u, std::thread::hardware_concurrency());
  }

  bool Jacobian(const Problem& problem, const Eigen::VectorXd& u, const ProblemEvaluation& center,
                Eigen::MatrixXd& jacobian) override {
    if (!center.ok) return false;
    const Eigen::Index n = u.size();
    const double h = step_;
    // offsets[i] = {a, b}: the two points u + a e_i, u + b e_i.
    std::vector<std::pair<double, double>> offsets(n);
    std::vector<Eigen::VectorXd> points;
    points.reserve(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (u[i] - h >= 0 && u[i] + h <= 1) {
        offsets[i] = {h, -h};
      } else if (u[i] + 2 * h <= 1) {
        offsets[i] = {h, 2 * h};
      } else {
        offsets[i] = {-h, -2 * h};
      }
      for (double offset : {offsets[i].first, offsets[i].second}) {
        Eigen::VectorXd point = u;
        point[i] += offset;
        points.push_back(FromUnit(problem, point));
      }
    }
    const std::vector<ProblemEvaluation> results = EvaluateBatch(problem, points, threads_);

    jacobian.resize(center.metrics.size(), n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const ProblemEvaluation& first = results[2 * i];
      const ProblemEvaluation& second = results[2 * i + 1];
      const auto [a, b] = offsets[i];
      if (first.ok && second.ok) {
        if (b == -a) {
          jacobian.col(i) = (first.metrics - second.metrics) / (2 * a);
        } else {
          jacobian.col(i) = (-3 * center.metrics + 4 * first.metrics - second.metrics) / (2 * a);
        }
      } else if (b == -a && (first.ok || second.ok)) {
        // A failed neighbour on one side: first-order difference from the other.
        const ProblemEvaluation& good = first.ok ? first : second;
        const double offset = first.ok ? a : b;
        jacobian.col(i) = (good.metrics - center.metrics) / offset;
      } else if (b != -a && first.ok) {
        jacobian.col(i) = (first.metrics - center.metrics) / a;
      } else {
        return false;
      }
    }
    return true;
  }

 private:
  int threads_;
  double step_;
};

class SuppliedGradient final : public GradientProvider {
 public:
  bool Jacobian(const Problem& problem, const Eigen::VectorXd& u, const ProblemEvaluation& center,
                Eigen::MatrixXd& jacobian) override {
    const Eigen::Index n = static_cast<Eigen::Index>(problem.variables.size());
    if (!center.ok || center.jacobian.rows() != center.metrics.size() ||
        center.jacobian.cols() != n) {
      return false;
    }
    for (const Objective& o : problem.objectives) {
      if (!center.jacobian.row(o.metric).allFinite()) return false;
    }
    for (const Constraint& c : problem.constraints) {
      if (!center.jacobian.row(c.metric).allFinite()) return false;
    }
    // d metric / du = d metric / dx * dx / du.
    jacobian = center.jacobian * UnitScale(problem, FromUnit(problem, u)).asDiagonal();
    return true;
  }
};

}  // namespace

std::unique_ptr<GradientProvider> MakeCentralDifferenceGradient(int threads, double step) {
  return std::make_unique<CentralDifferenceGradient>(threads, step);
}

std::unique_ptr<GradientProvider> MakeSuppliedGradient() {
  return std::make_unique<SuppliedGradient>();
}

}  // namespace halfcar
