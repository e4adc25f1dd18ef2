#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "io/errors.h"
#include "response/step_response.h"

namespace halfcar {

namespace internal {

std::complex<double> Phi1(std::complex<double> y) {
  const double x = y.real(), w = y.imag();
  if (std::abs(y) < 1e-5) {
    return 1.0 + y * (0.5 + y * (1.0 / 6.0 + y * (1.0 / 24.0)));
  }
  // e^{x + i w} - 1 = (expm1(x) cos w - 2 sin^2(w/2)) + i e^x sin w.
  const double s = std::sin(0.5 * w);
  const std::complex<double> em1(std::expm1(x) * std::cos(w) - 2.0 * s * s,
                                 std::exp(x) * std::sin(w));
  return em1 / y;
}

std::complex<double> ExpDividedDifference(std::complex<double> a, std::complex<double> b,
                                          double tau) {
  // = (e^{a tau} - e^{b tau}) / (a - b), factored on the slower-decaying exponent.
  if (a.real() >= b.real()) return std::exp(a * tau) * tau * Phi1((b - a) * tau);
  return std::exp(b * tau) * tau * Phi1((a - b) * tau);
}

}  // namespace internal

namespace {

using cd = std::complex<double>;

// (ea - eb) / (a - b) with ea = e^{a tau}, eb = e^{b tau} given; falls back to the expm1 form
// where the difference would cancel.
inline cd DividedDifferenceFromExponentials(cd a, cd b, cd ea, cd eb, double tau) {
  const cd d = a - b;
  if (std::norm(d) * tau * tau < 0.25) return internal::ExpDividedDifference(a, b, tau);
  return (ea - eb) / d;
}

// U N U' for symmetric positive semidefinite N, through its range when N is low rank.
template <typename Mat>
Mat ModalControlMatrix(const Mat& U, const Eigen::MatrixXd& N) {
  const Eigen::Index n = N.rows();
  // Columns of N that are nonzero span its range (G has few nonzero rows per column), but
  // the general route is an eigen factorization; for the sizes here a direct product of
  // the nonzero columns is exact and cheap.
  std::vector<Eigen::Index> cols;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (N.col(j).cwiseAbs().maxCoeff() > 0.0) cols.push_back(j);
  }
  // U N U' = sum over nonzero entries N_ij of U_:i N_ij U_:j'.
  Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic> UN = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index j : cols) {
    for (Eigen::Index i : cols) {
      if (N(i, j) != 0.0) UN.col(j) += U.col(i) * N(i, j);
    }
  }
  Mat M = Mat::Zero(n, n);
  for (Eigen::Index j : cols) M += UN.col(j) * U.col(j).transpose();
  return M;
}

}  // namespace

// Fixed-size storage for the half car (n = 10) keeps the many small complex products
// allocation-free and unrolled; other sizes use dynamic matrices.
template <int N>
struct SpectralImpl {
  using Mat = Eigen::Matrix<cd, N, N>;
  using Vec = Eigen::Matrix<cd, N, 1>;
  struct Interval {
    double tau;
    Vec c, pb;  // forward coefficients, backward preview coefficients
    Mat X;      // backward coefficients of q
    Mat Wff, Wfb;
  };
  Eigen::VectorXcd lambda;
  Mat V, U;
  std::vector<Interval> intervals;
  Vec q_tail;
  Mat W_tail;

  void Build(const PreviewClosedLoop& loop, std::vector<RoadStepHit> hits) {
    const Eigen::Index n = loop.Ac.rows();
    std::sort(hits.begin(), hits.end(),
              [](const RoadStepHit& a, const RoadStepHit& b) { return a.time < b.time; });
    Eigen::EigenSolver<Eigen::Matrix<double, N, N>> eig(loop.Ac, true);
    if (eig.info() != Eigen::Success) {
      throw SolverError("response: eigen-decomposition of the closed loop failed");
    }
    lambda = eig.eigenvalues();
    V = eig.eigenvectors();
    Eigen::PartialPivLU<Mat> lu(V);
    U = lu.inverse();
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!(lambda[k].real() < 0.0)) {
        std::ostringstream s;
        s << "response: closed loop not stable (eigenvalue " << lambda[k] << ")";
        throw SolverError(s.str());
      }
    }
    // Modal form: q = U x, x = V q; r = U' p, p_m(t) = sum_i e^{lambda_m (T_i - t)} beta_im.
    // N = G R^-1 G' has rank m (2 for the half car): factor it so M costs n^2 m, not n^3.
    const Mat M = ModalControlMatrix(U, loop.N);
    std::vector<Vec> beta(hits.size());
    for (size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].previewed) beta[i] = V.transpose() * (loop.S * hits[i].jump).cast<cd>();
    }
    Vec q = Vec::Zero(n);
    double t_a = 0.0;
    size_t next = 0;
    // Hits at t = 0 (no preview window) jump the state immediately.
    while (next < hits.size() && hits[next].time <= 0.0) {
      q += U * hits[next].jump.cast<cd>();
      ++next;
    }
    Vec e_tau(n);
    while (next < hits.size()) {
      const double t_b = hits[next].time;
      const double tau = t_b - t_a;
      if (tau > 0.0) {
        Interval iv;
        iv.tau = tau;
        iv.pb = Vec::Zero(n);
        for (size_t i = next; i < hits.size(); ++i) {
          if (!hits[i].previewed) continue;
          for (Eigen::Index m = 0; m < n; ++m) {
            iv.pb[m] += std::exp(lambda[m] * (hits[i].time - t_b)) * beta[i][m];
          }
        }
        for (Eigen::Index m = 0; m < n; ++m) e_tau[m] = std::exp(lambda[m] * tau);
        // Particular solution of q' = Lambda q - M p: q_k = sum_m X_km e^{lambda_m (t_b - t)}.
        iv.X.resize(n, n);
        for (Eigen::Index k = 0; k < n; ++k) {
          for (Eigen::Index m = 0; m < n; ++m) {
            iv.X(k, m) = M(k, m) * iv.pb[m] / (lambda[k] + lambda[m]);
          }
        }
        iv.c = q - iv.X * e_tau;
        iv.Wff.resize(n, n);
        iv.Wfb.resize(n, n);
        for (Eigen::Index j = 0; j < n; ++j) {
          for (Eigen::Index l = 0; l < n; ++l) {
            const cd lj = lambda[j], ll = std::conj(lambda[l]);
            const cd el = std::conj(e_tau[l]);
            // integral_0^tau e^{(lj + ll) s} ds and integral_0^tau e^{lj s} e^{ll (tau - s)} ds.
            iv.Wff(j, l) = DividedDifferenceFromExponentials(lj + ll, 0.0, e_tau[j] * el, 1.0, tau);
            iv.Wfb(j, l) = DividedDifferenceFromExponentials(lj, ll, e_tau[j], el, tau);
          }
        }
        q = e_tau.cwiseProduct(iv.c) + iv.X.rowwise().sum();
        intervals.push_back(std::move(iv));
      }
      while (next < hits.size() && hits[next].time <= t_b) {
        q += U * hits[next].jump.cast<cd>();
        ++next;
      }
      t_a = t_b;
    }
    // Tail: q(s) = e^{Lambda s} q_a, integral of e^{(lambda_j + conj lambda_l) s} = -1/(...).
    q_tail = q;
    W_tail.resize(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index l = 0; l < n; ++l) W_tail(j, l) = -1.0 / (lambda[j] + std::conj(lambda[l]));
    }
  }

  Eigen::MatrixXd Gramian(const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                          const Eigen::Ref<const Eigen::MatrixXd>& Or) const {
    using PMat = Eigen::Matrix<cd, Eigen::Dynamic, N>;
    const Eigen::Index p = Ox.rows();
    const PMat OxV = Ox.cast<cd>().lazyProduct(V);
    const PMat OrUt = Or.cast<cd>().lazyProduct(U.transpose());
    Eigen::MatrixXcd W = Eigen::MatrixXcd::Zero(p, p);
    // Products are evaluated into temporaries: a lazy product of a lazy product would
    // recompute the inner sums for every coefficient.
    PMat Fo, Bo, tmp;
    Eigen::MatrixXcd term(p, p);
    auto add_quadratic = [&](const PMat& left, const Mat& middle, const PMat& right, bool both) {
      tmp.noalias() = left.lazyProduct(middle);
      term.noalias() = tmp.lazyProduct(right.adjoint());
      W += term;
      if (both) W += term.adjoint();
    };
    for (const Interval& iv : intervals) {
      Fo = OxV * iv.c.asDiagonal();
      Bo = OxV.lazyProduct(iv.X);
      Bo += OrUt * iv.pb.asDiagonal();
      // Backward terms e^{lambda (tau - s)} integrate like forward ones: Wbb = Wff.
      add_quadratic(Fo, iv.Wff, Fo, false);
      add_quadratic(Bo, iv.Wff, Bo, false);
      add_quadratic(Fo, iv.Wfb, Bo, true);
    }
    Fo = OxV * q_tail.asDiagonal();
    add_quadratic(Fo, W_tail, Fo, false);
    Eigen::MatrixXd out = W.real();
    return 0.5 * (out + out.transpose());
  }
};

struct SpectralStepResponse::Impl {
  // Exactly one is used, chosen by the state dimension.
  std::unique_ptr<SpectralImpl<10>> fixed;
  std::unique_ptr<SpectralImpl<Eigen::Dynamic>> dynamic;
};

SpectralStepResponse::SpectralStepResponse(const PreviewClosedLoop& loop,
                                           const std::vector<RoadStepHit>& hits)
    : impl_(std::make_unique<Impl>()) {
  if (loop.Ac.rows() == 10) {
    impl_->fixed = std::make_unique<SpectralImpl<10>>();
    impl_->fixed->Build(loop, hits);
  } else {
    impl_->dynamic = std::make_unique<SpectralImpl<Eigen::Dynamic>>();
    impl_->dynamic->Build(loop, hits);
  }
}

SpectralStepResponse::~SpectralStepResponse() = default;
SpectralStepResponse::SpectralStepResponse(SpectralStepResponse&&) noexcept = default;
SpectralStepResponse& SpectralStepResponse::operator=(SpectralStepResponse&&) noexcept = default;

Eigen::MatrixXd SpectralStepResponse::Gramian(const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Or) const {
  return impl_->fixed ? impl_->fixed->Gramian(Ox, Or) : impl_->dynamic->Gramian(Ox, Or);
}

const Eigen::VectorXcd& SpectralStepResponse::eigenvalues() const {
  return impl_->fixed ? impl_->fixed->lambda : impl_->dynamic->lambda;
}

Eigen::MatrixXd SpectralStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or) {
  return SpectralStepResponse(loop, hits).Gramian(Ox, Or);
}

}  // namespace halfcar
