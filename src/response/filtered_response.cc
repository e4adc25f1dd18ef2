#include "response/filtered_response.h"

#include <stdexcept>

namespace halfcar {

AugmentedStepResponse AugmentWithFilters(const PreviewClosedLoop& loop,
                                         const std::vector<RoadStepHit>& hits,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                         const std::vector<LinearFilter>& filters) {
  if (static_cast<size_t>(Ox.rows()) != filters.size() || Or.rows() != Ox.rows()) {
    throw std::invalid_argument("AugmentWithFilters: one filter per output row");
  }
  const Eigen::Index n = loop.Ac.rows();
  Eigen::Index m = 0;
  for (const LinearFilter& f : filters) m += f.order();
  const Eigen::Index na = n + m, p = Ox.rows();
  AugmentedStepResponse a;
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
  a.hits = hits;
  for (RoadStepHit& h : a.hits) {
    Eigen::VectorXd jump = Eigen::VectorXd::Zero(na);
    jump.head(n) = h.jump;
    h.jump = jump;
  }
  return a;
}

Eigen::MatrixXd FilteredStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                            const std::vector<LinearFilter>& filters) {
  const AugmentedStepResponse a = AugmentWithFilters(loop, hits, Ox, Or, filters);
  return SpectralStepResponseGramian(a.loop, a.hits, a.Ox, a.Or);
}

}  // namespace halfcar
