#include "optimization/pareto_front.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/Geometry>

namespace halfcar {
namespace {

double Hypervolume2D(std::vector<Eigen::Vector2d> points, const Eigen::Vector2d& reference) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
  });
  double volume = 0;
  double ceiling = reference[1];  // lowest second objective so far
  for (const Eigen::Vector2d& p : points) {
    if (p[0] >= reference[0] || p[1] >= ceiling) continue;
    volume += (reference[0] - p[0]) * (ceiling - p[1]);
    ceiling = p[1];
  }
  return volume;
}

}  // namespace

bool Dominates(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a.array() <= b.array()).all() && (a.array() < b.array()).any();
}

std::vector<int> NonDominatedSorted(const std::vector<Eigen::VectorXd>& points) {
  std::vector<int> kept;
  for (size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < points.size() && !dominated; ++j) {
      dominated = j != i && (Dominates(points[j], points[i]) ||
                             (j < i && points[j] == points[i]));
    }
    if (!dominated) kept.push_back(static_cast<int>(i));
  }
  std::sort(kept.begin(), kept.end(), [&](int a, int b) {
    return std::lexicographical_compare(points[a].data(), points[a].data() + points[a].size(),
                                        points[b].data(), points[b].data() + points[b].size());
  });
  return kept;
}

double Hypervolume(const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& reference) {
  const Eigen::Index d = reference.size();
  if (d == 2) {
    std::vector<Eigen::Vector2d> p;
    for (const auto& point : points) p.emplace_back(point[0], point[1]);
    return Hypervolume2D(p, reference.head<2>());
  }
  if (d != 3) throw std::invalid_argument("hypervolume needs 2 or 3 objectives");
  std::vector<Eigen::VectorXd> inside;
  for (const auto& point : points) {
    if ((point.array() < reference.array()).all()) inside.push_back(point);
  }
  std::sort(inside.begin(), inside.end(), [](const auto& a, const auto& b) { return a[2] < b[2]; });
  // Between consecutive third-objective levels the dominated slice is the 2-D hypervolume of
  // the points below the level.
  double volume = 0;
  std::vector<Eigen::Vector2d> below;
  for (size_t i = 0; i < inside.size(); ++i) {
    below.emplace_back(inside[i][0], inside[i][1]);
    const double next = i + 1 < inside.size() ? inside[i + 1][2] : reference[2];
    if (next > inside[i][2]) volume += Hypervolume2D(below, reference.head<2>()) * (next - inside[i][2]);
  }
  return volume;
}

Eigen::VectorXd DefaultReferencePoint(const std::vector<Eigen::VectorXd>& points) {
  Eigen::VectorXd ideal = points.front(), nadir = points.front();
  for (const auto& p : points) {
    ideal = ideal.cwiseMin(p);
    nadir = nadir.cwiseMax(p);
  }
  Eigen::VectorXd reference(nadir.size());
  for (Eigen::Index k = 0; k < nadir.size(); ++k) {
    const double range = nadir[k] - ideal[k];
    reference[k] = nadir[k] + 0.1 * (range > 0 ? range : std::max(std::abs(nadir[k]), 1.0));
  }
  return reference;
}

int KneeIndex(const std::vector<Eigen::VectorXd>& points) {
  if (points.size() < 3) return -1;
  const Eigen::Index d = points.front().size();
  Eigen::VectorXd ideal = points.front(), nadir = points.front();
  for (const auto& p : points) {
    ideal = ideal.cwiseMin(p);
    nadir = nadir.cwiseMax(p);
  }
  const Eigen::VectorXd range = (nadir - ideal).cwiseMax(1e-300);
  std::vector<Eigen::VectorXd> normalized;
  for (const auto& p : points) normalized.push_back((p - ideal).cwiseQuotient(range));
  // Extremes: the best point in each objective.
  std::vector<Eigen::VectorXd> extremes;
  for (Eigen::Index k = 0; k < d; ++k) {
    // Ties (weakly dominated extremes) go to the point best in the others.
    auto it = std::min_element(normalized.begin(), normalized.end(),
                               [k](const auto& a, const auto& b) {
                                 return a[k] < b[k] || (a[k] == b[k] && a.sum() < b.sum());
                               });
    extremes.push_back(*it);
  }
  // Hyperplane normal . y = offset through the extremes, oriented away from the ideal (0).
  Eigen::VectorXd normal = Eigen::VectorXd::Ones(d) / std::sqrt(static_cast<double>(d));
  double offset = 1 / std::sqrt(static_cast<double>(d));
  Eigen::VectorXd candidate;
  if (d == 2) {
    const Eigen::Vector2d along = extremes[1] - extremes[0];
    candidate = Eigen::Vector2d(-along[1], along[0]);
  } else if (d == 3) {
    candidate = Eigen::Vector3d(extremes[1] - extremes[0])
                    .cross(Eigen::Vector3d(extremes[2] - extremes[0]));
  }
  if (candidate.size() == d && candidate.norm() > 1e-9) {
    normal = candidate.normalized();
    offset = normal.dot(extremes[0]);
    if (offset < 0) {
      normal = -normal;
      offset = -offset;
    }
  }
  int knee = -1;
  double farthest = -INFINITY;
  for (size_t i = 0; i < normalized.size(); ++i) {
    const double distance = offset - normal.dot(normalized[i]);  // > 0 on the ideal's side
    if (distance > farthest) {
      farthest = distance;
      knee = static_cast<int>(i);
    }
  }
  return knee;
}

}  // namespace halfcar
