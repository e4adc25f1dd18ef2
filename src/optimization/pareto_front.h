#pragma once
// Geometry of a finite Pareto front in objective space, all objectives minimized:
// non-dominated filtering, exact hypervolume (2-D and 3-D) and the knee point.
#include <vector>

#include <Eigen/Core>

namespace halfcar {

// a dominates b: a <= b in every objective and a < b in at least one.
bool Dominates(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

// Indices of the points no other point dominates; of several identical points the first is
// kept. Sorted by the first objective (then the second, ...).
std::vector<int> NonDominatedSorted(const std::vector<Eigen::VectorXd>& points);

// Lebesgue measure of the region dominated by `points` and bounded by `reference`
// (points not strictly better than the reference in every objective contribute nothing).
// Exact: a sweep in 2-D, slices along the third objective in 3-D (O(N^2 log N)). Throws
// std::invalid_argument for other dimensions.
double Hypervolume(const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& reference);

// Default reference point: nadir + 0.1 (nadir - ideal) of the front, per objective (a
// degenerate range uses 0.1 max(|nadir|, 1)), so the extreme points contribute.
Eigen::VectorXd DefaultReferencePoint(const std::vector<Eigen::VectorXd>& points);

// Knee: the point farthest, on the side of the ideal point, from the line (2-D) or plane
// (3-D) through the front's extreme points, in objective space normalized by ideal and
// nadir to [0, 1]. -1 for fewer than 3 points; the normalized simplex sum = 1 replaces a
// degenerate plane.
int KneeIndex(const std::vector<Eigen::VectorXd>& points);

}  // namespace halfcar
