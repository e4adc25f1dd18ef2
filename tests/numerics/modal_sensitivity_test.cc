#include "numerics/modal_sensitivity.h"

#include <algorithm>
#include <complex>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "control/preview_lqr.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

using cd = std::complex<double>;

Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd R(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) R(i, j) = normal(rng);
  }
  return R;
}

// The closed loop of the seed vehicle: complex pairs and two slow real hysteretic modes
// 1e-3 1/s apart, strongly non-normal (cheap control).
Eigen::MatrixXd SeedClosedLoop() {
  const Design d = testing::SeedDesign();
  const LinearHalfCar m = BuildLinearHalfCar(d.vehicle, {1.495, -0.091}, {1.496, -0.087});
  return DesignPreviewLqr(m, d.vehicle, d.control, d.road.speed).Ac;
}

// For each mode of `reference`, the mode of `m` it has become: pairs taken greedily by the
// distance of their eigenvalues, no mode of `m` twice.
std::vector<Eigen::Index> Match(const ModalDecomposition& reference, const ModalDecomposition& m) {
  const Eigen::Index n = reference.lambda.size();
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> pairs;
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index j = 0; j < n; ++j) pairs.emplace_back(std::abs(reference.lambda[k] - m.lambda[j]), k, j);
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<Eigen::Index> match(static_cast<std::size_t>(n), -1);
  std::vector<bool> taken(static_cast<std::size_t>(n), false);
  for (const auto& [distance, k, j] : pairs) {
    if (match[static_cast<std::size_t>(k)] >= 0 || taken[static_cast<std::size_t>(j)]) continue;
    match[static_cast<std::size_t>(k)] = j;
    taken[static_cast<std::size_t>(j)] = true;
  }
  return match;
}

// Eigenvalues and spectral projectors v_k u_k (independent of each eigenvector's scale and
// phase, which the decomposition at a moved matrix chooses anew) against Richardson central
// differences, each relative to its own derivative. The two slow hysteretic modes of the
// seed closed loop are 1e-3 1/s apart, so that their own eigenvalues and projectors turn
// within a step far smaller than any difference could resolve; for them the cluster's sum of
// eigenvalues and its projector P_8 + P_9 (smooth in the matrix) are compared.
TEST(DifferentiateModes, MatchesRichardsonDifferencesOfEigenvaluesAndProjectors) {
  const Eigen::MatrixXd A = SeedClosedLoop();
  const ModalDecomposition modes = Diagonalize(A);
  std::mt19937 rng(31);
  // Two directions: one over every entry, one over the hysteretic rows only (what the Bouc-Wen
  // coefficients change), scaled to the matrix.
  Eigen::MatrixXd hysteretic = Eigen::MatrixXd::Zero(10, 10);
  hysteretic.bottomRows(2) = RandomMatrix(2, 10, rng);
  const Eigen::MatrixXd directions[] = {RandomMatrix(10, 10, rng) * (A.norm() / 100),
                                        hysteretic};
  // The modes grouped: every mode alone, except eigenvalues within 5 % of each other.
  std::vector<std::vector<Eigen::Index>> clusters;
  for (Eigen::Index k = 0; k < 10; ++k) {
    bool placed = false;
    for (auto& c : clusters) {
      if (std::abs(modes.lambda[c[0]] - modes.lambda[k]) < 0.05 * std::abs(modes.lambda[k])) {
        c.push_back(k);
        placed = true;
      }
    }
    if (!placed) clusters.push_back({k});
  }
  ASSERT_EQ(clusters.size(), 9u);  // the slow pair is the one cluster
  for (const Eigen::MatrixXd& dA : directions) {
    const ModalTangent t = DifferentiateModes(modes, dA);
    const double h = 1e-7 / (dA.norm() / A.norm());
    struct Moved {
      ModalDecomposition m;
      std::vector<Eigen::Index> match;
    };
    auto moved = [&](double x) {
      Moved r{Diagonalize(A + x * dA), {}};
      r.match = Match(modes, r.m);
      return r;
    };
    const Moved p1 = moved(h), m1 = moved(-h), p2 = moved(h / 2), m2 = moved(-h / 2);
    for (const auto& cluster : clusters) {
      auto eigenvalue = [&](const Moved& m) {
        cd sum = 0.0;
        for (Eigen::Index k : cluster) sum += m.m.lambda[m.match[static_cast<std::size_t>(k)]];
        return sum;
      };
      auto projector = [&](const Moved& m) {
        Eigen::MatrixXcd P = Eigen::MatrixXcd::Zero(10, 10);
        for (Eigen::Index k : cluster) {
          const Eigen::Index j = m.match[static_cast<std::size_t>(k)];
          P += m.m.V.col(j) * m.m.U.row(j);
        }
        return P;
      };
      cd exact_dl = 0.0;
      Eigen::MatrixXcd exact_dP = Eigen::MatrixXcd::Zero(10, 10);
      for (Eigen::Index k : cluster) {
        exact_dl += t.dlambda[k];
        exact_dP += t.dV.col(k) * modes.U.row(k) + modes.V.col(k) * t.dU.row(k);
      }
      const cd dl = (4.0 * (eigenvalue(p2) - eigenvalue(m2)) / h -
                     (eigenvalue(p1) - eigenvalue(m1)) / (2 * h)) / 3.0;
      EXPECT_LT(std::abs(exact_dl - dl), 1e-6 * std::abs(dl))
          << "mode " << cluster[0] << ": exact " << exact_dl << ", differences " << dl;
      const Eigen::MatrixXcd dP = (4.0 * (projector(p2) - projector(m2)) / h -
                                   (projector(p1) - projector(m1)) / (2 * h)) / 3.0;
      EXPECT_LT((exact_dP - dP).norm(), 1e-6 * dP.norm()) << "mode " << cluster[0];
    }
    // U V = I is kept: dU V + U dV = 0.
    EXPECT_LT((t.dU * modes.V + modes.U * t.dV).norm(),
              1e-10 * (t.dU.norm() * modes.V.norm() + modes.U.norm() * t.dV.norm()));
  }
}

// ModesAdjoint is DifferentiateModes' transpose: <A bar, dA> = <lambda bar, d lambda> +
// <V bar, dV> + <U bar, dU> for any bars and any dA, to round-off.
TEST(ModesAdjoint, IsTheTransposeOfDifferentiateModes) {
  const Eigen::MatrixXd A = SeedClosedLoop();
  const ModalDecomposition modes = Diagonalize(A);
  std::mt19937 rng(32);
  auto complex_random = [&](Eigen::Index r, Eigen::Index c) {
    Eigen::MatrixXcd m(r, c);
    m.real() = RandomMatrix(r, c, rng);
    m.imag() = RandomMatrix(r, c, rng);
    return m;
  };
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXcd lambda_bar = complex_random(10, 1);
    const Eigen::MatrixXcd V_bar = complex_random(10, 10), U_bar = complex_random(10, 10);
    const Eigen::MatrixXd A_bar = ModesAdjoint(modes, lambda_bar, V_bar, U_bar);
    const Eigen::MatrixXd dA = RandomMatrix(10, 10, rng);
    const ModalTangent t = DifferentiateModes(modes, dA);
    auto inner = [](const auto& x, const auto& y) { return (x.conjugate().cwiseProduct(y)).sum().real(); };
    const double forward = inner(lambda_bar, t.dlambda) + inner(V_bar, t.dV) + inner(U_bar, t.dU);
    const double adjoint = A_bar.cwiseProduct(dA).sum();
    const double scale = lambda_bar.cwiseAbs().dot(t.dlambda.cwiseAbs()) +
                         V_bar.cwiseAbs().cwiseProduct(t.dV.cwiseAbs()).sum() +
                         U_bar.cwiseAbs().cwiseProduct(t.dU.cwiseAbs()).sum();
    EXPECT_NEAR(adjoint, forward, 1e-12 * scale) << trial;
  }
}

}  // namespace
}  // namespace halfcar
