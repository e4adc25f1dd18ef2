#include "response/filtered_response.h"

#include <algorithm>
#include <complex>
#include <sstream>
#include <stdexcept>

#include "base/errors.h"

namespace halfcar {

namespace {

// AugmentWithFilters into `a`, whose storage is reused when the sizes match.
void AugmentInto(const PreviewClosedLoop& loop, const std::vector<RoadStepHit>& hits,
                 const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                 const Eigen::Ref<const Eigen::MatrixXd>& Or,
                 const std::vector<LinearFilter>& filters, AugmentedStepResponse& a) {
  if (static_cast<size_t>(Ox.rows()) != filters.size() || Or.rows() != Ox.rows()) {
    throw std::invalid_argument("AugmentWithFilters: one filter per output row");
  }
  const Eigen::Index n = loop.Ac.rows();
  Eigen::Index m = 0;
  for (const LinearFilter& f : filters) m += f.order();
  const Eigen::Index na = n + m, p = Ox.rows();
  a.loop.Ac = Eigen::MatrixXd::Zero(na, na);
  a.loop.N = Eigen::MatrixXd::Zero(na, na);
  a.loop.S = Eigen::MatrixXd::Zero(na, na);
  a.loop.Ac.topLeftCorner(n, n) = loop.Ac;
  a.loop.N.topLeftCorner(n, n) = loop.N;
  a.loop.S.topLeftCorner(n, n) = loop.S;
  a.Ox = Eigen::MatrixXd::Zero(p, na);
  a.Or = Eigen::MatrixXd::Zero(p, na);
  Eigen::Index at = n;
  for (Eigen::Index j = 0; j < p; ++j) {
    const LinearFilter& f = filters[static_cast<size_t>(j)];
    const Eigen::Index k = f.order();
    a.loop.Ac.block(at, at, k, k) = f.A;
    a.loop.Ac.block(at, 0, k, n) = f.B * Ox.row(j);
    a.loop.N.block(at, 0, k, n) = -f.B * Or.row(j);
    a.Ox.row(j).head(n) = f.D * Ox.row(j);
    a.Ox.block(j, at, 1, k) = f.C;
    a.Or.row(j).head(n) = f.D * Or.row(j);
    at += k;
  }
  a.hits.resize(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) {
    a.hits[i].time = hits[i].time;
    a.hits[i].previewed = hits[i].previewed;
    a.hits[i].jump = Eigen::VectorXd::Zero(na);
    a.hits[i].jump.head(n) = hits[i].jump;
  }
}

}  // namespace

AugmentedStepResponse AugmentWithFilters(const PreviewClosedLoop& loop,
                                         const std::vector<RoadStepHit>& hits,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                         const std::vector<LinearFilter>& filters) {
  AugmentedStepResponse a;
  AugmentInto(loop, hits, Ox, Or, filters, a);
  return a;
}

namespace {

// AugmentedModes into `a`, whose storage is reused when the sizes match.
void AugmentedModesInto(const ModalDecomposition& loop_modes,
                        const ModalDecomposition& filter_modes,
                        const Eigen::Ref<const Eigen::MatrixXd>& E, ModalDecomposition& a) {
  using cd = std::complex<double>;
  const Eigen::Index n = loop_modes.lambda.size(), m = filter_modes.lambda.size();
  // F = U_w E V: the coupling between the two sets of modes.
  const Eigen::MatrixXcd F = filter_modes.U * (E.cast<cd>() * loop_modes.V);
  Eigen::MatrixXcd G(m, n);  // G_pk = F_pk / (lambda_k - mu_p)
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index p = 0; p < m; ++p) {
      const cd d = loop_modes.lambda[k] - filter_modes.lambda[p];
      // |d| > 1e-8 max(|lambda_k|, |mu_p|), in squares (no square roots in the loop).
      const double scale = std::max(std::norm(loop_modes.lambda[k]), std::norm(filter_modes.lambda[p]));
      if (!(std::norm(d) > 1e-16 * scale)) {
        std::ostringstream s;
        s << "weighting filter mode " << filter_modes.lambda[p]
          << " coincides with a closed-loop mode " << loop_modes.lambda[k];
        throw SolverError(s.str());
      }
      G(p, k) = F(p, k) / d;
    }
  }
  a.lambda.resize(n + m);
  a.lambda << loop_modes.lambda, filter_modes.lambda;
  a.V = Eigen::MatrixXcd::Zero(n + m, n + m);
  a.U = Eigen::MatrixXcd::Zero(n + m, n + m);
  a.V.topLeftCorner(n, n) = loop_modes.V;
  a.V.bottomLeftCorner(m, n) = filter_modes.V * G;
  a.V.bottomRightCorner(m, m) = filter_modes.V;
  a.U.topLeftCorner(n, n) = loop_modes.U;
  a.U.bottomLeftCorner(m, n) = -G * loop_modes.U;
  a.U.bottomRightCorner(m, m) = filter_modes.U;
}

}  // namespace

ModalDecomposition AugmentedModes(const ModalDecomposition& loop_modes,
                                  const ModalDecomposition& filter_modes,
                                  const Eigen::Ref<const Eigen::MatrixXd>& E) {
  ModalDecomposition a;
  AugmentedModesInto(loop_modes, filter_modes, E, a);
  return a;
}

ModalDecomposition FilterModes(const std::vector<LinearFilter>& filters) {
  Eigen::Index m = 0;
  for (const LinearFilter& f : filters) m += f.order();
  ModalDecomposition d;
  d.lambda.resize(m);
  d.V = Eigen::MatrixXcd::Zero(m, m);
  d.U = Eigen::MatrixXcd::Zero(m, m);
  Eigen::Index at = 0;
  for (const LinearFilter& f : filters) {
    const ModalDecomposition b = Diagonalize(f.A);
    const Eigen::Index k = f.order();
    d.lambda.segment(at, k) = b.lambda;
    d.V.block(at, at, k, k) = b.V;
    d.U.block(at, at, k, k) = b.U;
    at += k;
  }
  return d;
}

Eigen::MatrixXd FilteredStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                            const std::vector<LinearFilter>& filters,
                                            const ModalDecomposition* loop_modes,
                                            const ModalDecomposition* filter_modes) {
  if (!loop_modes) {
    const AugmentedStepResponse a = AugmentWithFilters(loop, hits, Ox, Or, filters);
    return SpectralStepResponseGramian(a.loop, a.hits, a.Ox, a.Or);
  }
  // The augmented system and its modes stay with the thread: allocated afresh on every call,
  // their 32 x 32 matrices made the heap shrink and regrow, and two threads evaluating
  // designs serialized on the page faults (1.35x instead of about 2x).
  thread_local AugmentedStepResponse a;
  thread_local ModalDecomposition modes;
  AugmentInto(loop, hits, Ox, Or, filters, a);
  const Eigen::Index n = loop.Ac.rows();
  AugmentedModesInto(*loop_modes, filter_modes ? *filter_modes : FilterModes(filters),
                     a.loop.Ac.bottomLeftCorner(a.loop.Ac.rows() - n, n), modes);
  return ProjectedSpectralGramian(a.loop, a.hits, modes, a.Ox, a.Or);
}

ModalTangent DifferentiateAugmentedModes(const ModalDecomposition& loop_modes,
                                         const ModalTangent& loop_tangent,
                                         const ModalDecomposition& filter_modes,
                                         const Eigen::Ref<const Eigen::MatrixXd>& E,
                                         const Eigen::Ref<const Eigen::MatrixXd>& dE) {
  using cd = std::complex<double>;
  const Eigen::Index n = loop_modes.lambda.size(), m = filter_modes.lambda.size();
  const Eigen::MatrixXcd UwE = filter_modes.U * E.cast<cd>();
  const Eigen::MatrixXcd F = UwE * loop_modes.V;
  const Eigen::MatrixXcd dF = filter_modes.U * (dE.cast<cd>() * loop_modes.V) + UwE * loop_tangent.dV;
  Eigen::MatrixXcd G(m, n), dG(m, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index p = 0; p < m; ++p) {
      const cd d = loop_modes.lambda[k] - filter_modes.lambda[p];
      G(p, k) = F(p, k) / d;
      dG(p, k) = (dF(p, k) - G(p, k) * loop_tangent.dlambda[k]) / d;
    }
  }
  ModalTangent t;
  t.dlambda = Eigen::VectorXcd::Zero(n + m);
  t.dlambda.head(n) = loop_tangent.dlambda;
  t.dV = Eigen::MatrixXcd::Zero(n + m, n + m);
  t.dU = Eigen::MatrixXcd::Zero(n + m, n + m);
  t.dV.topLeftCorner(n, n) = loop_tangent.dV;
  t.dV.bottomLeftCorner(m, n) = filter_modes.V * dG;
  t.dU.topLeftCorner(n, n) = loop_tangent.dU;
  t.dU.bottomLeftCorner(m, n) = -(dG * loop_modes.U + G * loop_tangent.dU);
  return t;
}

FilteredGramianAdjoint::FilteredGramianAdjoint(const PreviewClosedLoop& loop,
                                               const std::vector<RoadStepHit>& hits,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                               const std::vector<LinearFilter>& filters,
                                               const ModalDecomposition& loop_modes,
                                               const ModalDecomposition& filter_modes)
    : loop_(loop), hits_(hits), Ox_(Ox), Or_(Or), filters_(filters), loop_modes_(loop_modes) {
  using cd = std::complex<double>;
  augmented_ = AugmentWithFilters(loop, hits, Ox, Or, filters);
  const Eigen::Index n = loop.Ac.rows(), m = augmented_.loop.Ac.rows() - n, p = Ox.rows();
  const Eigen::MatrixXd E = augmented_.loop.Ac.bottomLeftCorner(m, n);
  modes_ = AugmentedModes(loop_modes, filter_modes, E);
  // The same operations as FilteredStepResponseGramian's: the same value.
  value_ = internal::RecordedProjectedSpectralGramian(augmented_.loop, augmented_.hits, modes_,
                                                      augmented_.Ox, augmented_.Or, &record_);
  const Eigen::MatrixXcd F = filter_modes.U * (E.cast<cd>() * loop_modes.V);
  coupling_.resize(m, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index q = 0; q < m; ++q) {
      coupling_(q, k) = F(q, k) / (loop_modes.lambda[k] - filter_modes.lambda[q]);
    }
  }
  Eigen::MatrixXd Bw = Eigen::MatrixXd::Zero(m, p);
  Eigen::Index at = 0;
  for (Eigen::Index j = 0; j < p; ++j) {
    const Eigen::Index k = filters[static_cast<std::size_t>(j)].order();
    Bw.block(at, j, k, 1) = filters[static_cast<std::size_t>(j)].B;
    at += k;
  }
  UwBw_ = filter_modes.U * Bw.cast<cd>();
}

std::vector<ClosedLoopGradient> FilteredGramianAdjoint::Gradients(
    const std::vector<Eigen::MatrixXd>& seeds) const {
  using CM = Eigen::MatrixXcd;
  using cd = std::complex<double>;
  const Eigen::Index n = loop_.Ac.rows(), m = modes_.lambda.size() - n, p = Ox_.rows();
  const CM& Vc = loop_modes_.V;
  const CM& Uc = loop_modes_.U;
  const CM& G = coupling_;
  const Eigen::MatrixXd Oxa = augmented_.Ox.leftCols(n), Ora = augmented_.Or.leftCols(n);
  const CM Hw = record_.OxV.rightCols(m);             // C_w V_w: constant
  const CM Mc = Uc * loop_.N.cast<cd>() * Uc.transpose();
  const CM UwE = UwBw_ * Ox_.cast<cd>();              // U_w E, E = B_w Ox
  const CM UwN3 = -(UwBw_ * Or_.cast<cd>());          // U_w N3, N3 = -B_w Or (N's filter rows)
  Eigen::VectorXd D(p);
  for (Eigen::Index j = 0; j < p; ++j) D[j] = filters_[static_cast<std::size_t>(j)].D;
  std::vector<Eigen::VectorXcd> jumps(hits_.size());
  for (std::size_t i = 0; i < hits_.size(); ++i) jumps[i] = Uc * hits_[i].jump.cast<cd>();

  const std::vector<ModalGramianGradient> modal = ProjectedGramianAdjoint(record_, seeds, n);
  std::vector<ClosedLoopGradient> out;
  out.reserve(modal.size());
  for (const ModalGramianGradient& g : modal) {
    ClosedLoopModalGradient c;
    c.lambda = g.lambda.head(n);
    c.time = g.time;
    CM Gbar = CM::Zero(m, n);
    // OxV_aug's closed-loop columns: Ox_aug,x V + C_w V_w G.
    const CM OxVbar = g.OxV.leftCols(n);
    const Eigen::MatrixXd Oxa_bar = (OxVbar * Vc.adjoint()).real();
    c.V = Oxa.transpose() * OxVbar;
    Gbar += Hw.adjoint() * OxVbar;
    // OrU_aug's: Or_aug,x U' (its filter columns meet no preview coefficient).
    const CM OrUbar = g.OrU.leftCols(n);
    const Eigen::MatrixXd Ora_bar = (OrUbar * Uc.conjugate()).real();
    c.U = OrUbar.transpose() * Ora;
    // M_aug's closed-loop columns: [M; -G M + U_w N3 U'].
    const CM Mbar_fc = g.M.bottomLeftCorner(m, n);
    c.M = g.M.topLeftCorner(n, n) - G.adjoint() * Mbar_fc;
    Gbar -= Mbar_fc * Mc.adjoint();
    c.U += Mbar_fc.transpose() * UwN3.conjugate();
    const Eigen::MatrixXd Or_bar_N = -(UwBw_.adjoint() * Mbar_fc * Uc.conjugate()).real();
    // beta_aug = [beta; 0], u_aug = [u; -G u].
    c.beta.resize(hits_.size());
    c.jump.resize(hits_.size());
    for (std::size_t i = 0; i < hits_.size(); ++i) {
      if (g.beta[i].size()) c.beta[i] = g.beta[i].head(n);
      c.jump[i] = g.jump[i].head(n) - G.adjoint() * g.jump[i].tail(m);
      Gbar -= g.jump[i].tail(m) * jumps[i].adjoint();
    }
    // G = (U_w E V) ./ Delta, Delta_qk = lambda_k - mu_q.
    CM Phibar(m, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      for (Eigen::Index q = 0; q < m; ++q) {
        const cd d = loop_modes_.lambda[k] - modes_.lambda[n + q];
        Phibar(q, k) = Gbar(q, k) / std::conj(d);
        c.lambda[k] -= Gbar(q, k) * std::conj(G(q, k) / d);
      }
    }
    const Eigen::MatrixXd Ox_bar_E = (UwBw_.adjoint() * Phibar * Vc.adjoint()).real();
    c.V += UwE.adjoint() * Phibar;
    // The filtered rows' inputs: Ox_aug,x = D Ox, Or_aug,x = D Or, E = B_w Ox, N3 = -B_w Or.
    c.Ox = D.asDiagonal() * Oxa_bar + Ox_bar_E;
    c.Or = D.asDiagonal() * Ora_bar + Or_bar_N;
    out.push_back(ClosedLoopGradientOf(loop_, loop_modes_, hits_, c));
  }
  return out;
}

}  // namespace halfcar
