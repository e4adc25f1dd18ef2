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

}  // namespace halfcar
