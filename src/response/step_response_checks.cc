// Independent routes to the step-response Gramian, for cross-checking the spectral method.
#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <boost/math/quadrature/gauss.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/lyapunov.h"
#include "response/step_response.h"

namespace halfcar {

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using cd = std::complex<double>;

std::vector<RoadStepHit> Sorted(std::vector<RoadStepHit> hits) {
  std::sort(hits.begin(), hits.end(),
            [](const RoadStepHit& a, const RoadStepHit& b) { return a.time < b.time; });
  return hits;
}

// r(0+) = sum over previewed hits with T_i > 0 of e^{Ac' T_i} S d_i.
VectorXd InitialPreviewSignal(const PreviewClosedLoop& loop, const std::vector<RoadStepHit>& hits) {
  VectorXd r = VectorXd::Zero(loop.Ac.rows());
  for (const auto& h : hits) {
    if (h.previewed && h.time > 0.0) {
      const MatrixXd E = (loop.Ac.transpose() * h.time).exp();
      r += E * (loop.S * h.jump);
    }
  }
  return r;
}

}  // namespace

MatrixXd VanLoanStepResponseGramian(const PreviewClosedLoop& loop,
                                    const std::vector<RoadStepHit>& hits_in,
                                    const Eigen::Ref<const MatrixXd>& Ox,
                                    const Eigen::Ref<const MatrixXd>& Or) {
  const Eigen::Index n = loop.Ac.rows();
  const std::vector<RoadStepHit> hits = Sorted(hits_in);
  MatrixXd H = MatrixXd::Zero(2 * n, 2 * n);
  H.topLeftCorner(n, n) = loop.Ac;
  H.topRightCorner(n, n) = -loop.N;
  H.bottomRightCorner(n, n) = -loop.Ac.transpose();
  MatrixXd O(Ox.rows(), 2 * n);
  O << Ox, Or;

  VectorXd xi = VectorXd::Zero(2 * n);
  xi.tail(n) = InitialPreviewSignal(loop, hits);
  MatrixXd gram = MatrixXd::Zero(2 * n, 2 * n);
  double t = 0.0;
  for (const auto& h : hits) {
    const double tau = h.time - t;
    if (tau > 0.0) {
      // Van Loan: exp([[-H, xi xi'], [0, H']] tau) = [[., F12], [0, F22]],
      // integral_0^tau e^{H s} xi xi' e^{H' s} ds = F22' F12.
      MatrixXd C = MatrixXd::Zero(4 * n, 4 * n);
      C.topLeftCorner(2 * n, 2 * n) = -H * tau;
      C.topRightCorner(2 * n, 2 * n) = xi * xi.transpose() * tau;
      C.bottomRightCorner(2 * n, 2 * n) = H.transpose() * tau;
      const MatrixXd F = C.exp();
      const MatrixXd F22 = F.bottomRightCorner(2 * n, 2 * n);
      gram += F22.transpose() * F.topRightCorner(2 * n, 2 * n);
      xi = F22.transpose() * xi;
      t = h.time;
    }
    xi.head(n) += h.jump;
    if (h.previewed && h.time > 0.0) xi.tail(n) -= loop.S * h.jump;
  }
  // Tail: r = 0, x' = Ac x: integral x x' = lyap(Ac, x x').
  const VectorXd x = xi.head(n);
  MatrixXd tail = Lyap(loop.Ac, x * x.transpose());
  gram.topLeftCorner(n, n) += tail;
  MatrixXd out = O * gram * O.transpose();
  return 0.5 * (out + out.transpose());
}

MatrixXd FrequencyDomainStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits_in,
                                            const Eigen::Ref<const MatrixXd>& Ox,
                                            const Eigen::Ref<const MatrixXd>& Or,
                                            double max_frequency, const RowWeights& row_weights) {
  const Eigen::Index n = loop.Ac.rows();
  const Eigen::Index p = Ox.rows();
  const std::vector<RoadStepHit> hits = Sorted(hits_in);
  const MatrixXcd I = MatrixXcd::Identity(n, n);
  const MatrixXcd Ac = loop.Ac.cast<cd>();
  const MatrixXcd AcT = loop.Ac.transpose().cast<cd>();

  struct PreviewTerm {
    double T;
    MatrixXcd expAcT;  // e^{Ac' T}
    VectorXcd Sd;
  };
  std::vector<PreviewTerm> previews;
  double t_max = 0.0;
  for (const auto& h : hits) {
    t_max = std::max(t_max, h.time);
    if (h.previewed && h.time > 0.0) {
      previews.push_back({h.time, (loop.Ac.transpose() * h.time).exp().cast<cd>(),
                          (loop.S * h.jump).cast<cd>()});
    }
  }

  auto transform = [&](double w) -> VectorXcd {
    const cd iw(0.0, w);
    VectorXcd r_hat = VectorXcd::Zero(n);
    for (const auto& pt : previews) {
      const MatrixXcd Ashift = AcT + iw * I;
      const VectorXcd rhs = (pt.expAcT * std::exp(iw * pt.T) - I) * pt.Sd;
      r_hat += std::exp(-iw * pt.T) * Ashift.partialPivLu().solve(rhs);
    }
    VectorXcd forcing = -loop.N.cast<cd>() * r_hat;
    for (const auto& h : hits) forcing += std::exp(-iw * h.time) * h.jump.cast<cd>();
    const VectorXcd x_hat = (iw * I - Ac).partialPivLu().solve(forcing);
    return Ox.cast<cd>() * x_hat + Or.cast<cd>() * r_hat;
  };

  // Panels narrow enough to resolve e^{-i w T} oscillations and the closed-loop resonances.
  const double period = t_max > 0.0 ? 2.0 * M_PI / t_max : 1e9;
  const double base_width = std::min(0.25, period / 4.0);
  MatrixXd integral = MatrixXd::Zero(p, p);
  using Gauss = boost::math::quadrature::gauss<double, 20>;
  double w0 = 0.0;
  while (w0 < max_frequency) {
    const double width = std::min({std::max(base_width, 0.02 * w0), period / 2.0,
                                   max_frequency - w0});
    const double mid = w0 + 0.5 * width, half = 0.5 * width;
    const auto& abscissa = Gauss::abscissa();
    const auto& weights = Gauss::weights();
    for (size_t k = 0; k < abscissa.size(); ++k) {
      const double offsets[2] = {abscissa[k], -abscissa[k]};
      for (int sgn = 0; sgn < (abscissa[k] == 0.0 ? 1 : 2); ++sgn) {
        const double w = mid + half * offsets[sgn];
        VectorXcd o = transform(w);
        if (row_weights) o = o.cwiseProduct(row_weights(w));
        integral += weights[k] * half * (o * o.adjoint()).real();
      }
    }
    w0 += width;
  }

  if (row_weights) return 0.5 * (integral + integral.transpose()) / M_PI;
  // Tail beyond max_frequency: o_hat ~ sum_e j_e e^{-i w t_e} / (i w), j_e the jump of o at t_e.
  std::vector<std::pair<double, VectorXd>> jumps;
  {
    VectorXd j0 = Or * InitialPreviewSignal(loop, hits);
    jumps.push_back({0.0, j0});
    for (const auto& h : hits) {
      VectorXd j = Ox * h.jump;
      if (h.previewed && h.time > 0.0) j -= Or * (loop.S * h.jump);
      jumps.push_back({h.time, j});
    }
  }
  const double W = max_frequency;
  for (const auto& [ta, ja] : jumps) {
    for (const auto& [tb, jb] : jumps) {
      const double a = tb - ta;  // integrand j_a j_b' cos(a w) / w^2
      // integral_W^inf cos(a w) / w^2 dw: 1/W for a = 0, else by parts
      // -sin(aW)/(a W^2) + O(1/(a^2 W^3)) (|a| W >> 1 holds for distinct hit times).
      const double tail = a == 0.0 ? 1.0 / W : -std::sin(a * W) / (a * W * W);
      integral += tail * ja * jb.transpose();
    }
  }
  MatrixXd out = integral / M_PI;
  return 0.5 * (out + out.transpose());
}

}  // namespace halfcar
