#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "base/errors.h"
#include "numerics/complex_product.h"
#include "response/step_response.h"
#include "response/step_response_tangent.h"

namespace halfcar {

namespace internal {

std::complex<double> Phi1(std::complex<double> y) {
  const double x = y.real(), w = y.imag();
  if (std::norm(y) < 1e-10) {  // |y| < 1e-5 without hypot's cost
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

// U N U' for N that is nonzero only on a few rows and columns (N = G R^-1 G', G with few
// nonzero rows; with filter states appended, also the filters' rows): the product runs over
// that kr x kc block only, n^2 k instead of n^3.
template <int N>
Eigen::Matrix<cd, N, N> ModalControlMatrix(const Eigen::Matrix<cd, N, N>& U,
                                           const Eigen::MatrixXd& Nmat) {
  const Eigen::Index n = Nmat.rows();
  std::vector<Eigen::Index> rows, cols;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (Nmat.row(j).cwiseAbs().maxCoeff() > 0.0) rows.push_back(j);
    if (Nmat.col(j).cwiseAbs().maxCoeff() > 0.0) cols.push_back(j);
  }
  const Eigen::Index kr = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index kc = static_cast<Eigen::Index>(cols.size());
  // Storage bounded by N: no heap allocation for the fixed-size case.
  Eigen::Matrix<cd, N, Eigen::Dynamic, 0, N, N> Ur(n, kr), Uc(n, kc);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N> Nk(kr, kc);
  for (Eigen::Index a = 0; a < kr; ++a) Ur.col(a) = U.col(rows[a]);
  for (Eigen::Index b = 0; b < kc; ++b) {
    Uc.col(b) = U.col(cols[b]);
    for (Eigen::Index a = 0; a < kr; ++a) Nk(a, b) = Nmat(rows[a], cols[b]);
  }
  const Eigen::Matrix<cd, N, Eigen::Dynamic, 0, N, N> UrNk = Ur * Nk.template cast<cd>();
  return UrNk * Uc.transpose();
}

// beta_i = V' S d_i of every previewed hit (the preview signal's modal coefficients at T_i).
template <class Vec, class Mat>
std::vector<Vec> PreviewBetas(const std::vector<RoadStepHit>& hits, const Mat& V,
                              const Eigen::MatrixXd& S) {
  std::vector<Vec> beta(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) {
    if (hits[i].previewed) beta[i] = V.transpose() * (S * hits[i].jump).cast<cd>();
  }
  return beta;
}

// Applies the hits at t = 0 (no preview window) to the modal state q; returns the first hit
// after them (hits sorted by time).
template <class Vec, class Mat>
size_t JumpsAtStart(const std::vector<RoadStepHit>& hits, const Mat& U, Vec& q) {
  size_t next = 0;
  while (next < hits.size() && hits[next].time <= 0.0) {
    q += U * hits[next].jump.cast<cd>();
    ++next;
  }
  return next;
}

// Throws SolverError unless every mode decays.
void CheckStable(const Eigen::VectorXcd& lambda) {
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (!(lambda[k].real() < 0.0)) {
      std::ostringstream s;
      s << "response: closed loop not stable (eigenvalue " << lambda[k] << ")";
      throw SolverError(s.str(), SolverFailure::kUnstable);
    }
  }
}

// Coefficients of the preview signal on the interval ending at t_b: p_m(t) = pb_m
// e^{lambda_m (t_b - t)}, summed over the previewed hits from `next` on.
template <class Vec, class Beta>
void PreviewCoefficients(const std::vector<RoadStepHit>& hits, size_t next,
                         const std::vector<Beta>& beta, const Eigen::VectorXcd& lambda,
                         double t_b, Vec& pb) {
  const Eigen::Index n = lambda.size();
  pb.setZero();
  for (size_t i = next; i < hits.size(); ++i) {
    if (!hits[i].previewed) continue;
    for (Eigen::Index m = 0; m < n; ++m) {
      pb[m] += std::exp(lambda[m] * (hits[i].time - t_b)) * beta[i][m];
    }
  }
}

// integral_0^tau e^{(lj + conj ll) s} ds and integral_0^tau e^{lj s} e^{conj ll (tau - s)} ds
// (e_tau = e^{lambda tau}); both are Hermitian in (j, l), and the entry of the conjugate
// modes (`conjugate`, ConjugateModes) is the conjugate one: on the lower triangle only the
// columns of real modes and of the first mode of each pair are computed.
template <class Mat, class Vec, class Index>
void IntervalIntegrals(const Eigen::VectorXcd& lambda, const Vec& e_tau, double tau,
                       const Index& conjugate, Mat& Wff, Mat& Wfb) {
  const Eigen::Index n = lambda.size();
  for (Eigen::Index l = 0; l < n; ++l) {
    if (conjugate[l] < l) {
      // (j, l) with j >= l is the conjugate of (conj j, conj l), on or below the diagonal too
      // (conj l = l - 1, and conj j >= j - 1).
      for (Eigen::Index j = l; j < n; ++j) {
        Wff(j, l) = std::conj(Wff(conjugate[j], conjugate[l]));
        Wfb(j, l) = std::conj(Wfb(conjugate[j], conjugate[l]));
      }
      continue;
    }
    const cd ll = std::conj(lambda[l]);
    const cd el = std::conj(e_tau[l]);
    for (Eigen::Index j = l; j < n; ++j) {
      const cd lj = lambda[j];
      Wff(j, l) = DividedDifferenceFromExponentials(lj + ll, 0.0, e_tau[j] * el, 1.0, tau);
      Wfb(j, l) = DividedDifferenceFromExponentials(lj, ll, e_tau[j], el, tau);
    }
  }
  for (Eigen::Index l = 0; l < n; ++l) {
    for (Eigen::Index j = l + 1; j < n; ++j) {
      Wff(l, j) = std::conj(Wff(j, l));
      Wfb(l, j) = std::conj(Wfb(j, l));
    }
  }
}

// The index of each mode's conjugate by the eigenvalues alone: a complex eigenvalue followed
// by its exact conjugate (as every decomposition here lists them) pairs with it; any other
// mode is its own.
Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> ConjugateEigenvalues(const Eigen::VectorXcd& lambda) {
  const Eigen::Index n = lambda.size();
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> conjugate(n);
  for (Eigen::Index k = 0; k < n; ++k) conjugate[k] = k;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (lambda[k].imag() != 0.0 && lambda[k + 1] == std::conj(lambda[k])) {
      conjugate[k] = k + 1;
      conjugate[k + 1] = k;
      ++k;
    }
  }
  return conjugate;
}

}  // namespace

// Fixed-size storage for the half car (n = 10) keeps the small complex products
// allocation-free and unrolled; other sizes use dynamic matrices.
//
// On every interval the modal state is q(s) = e^{Lambda s} c + MI diag(pb) e^{Lambda (tau - s)} 1
// with MI = [M_km / (lambda_k + lambda_m)], and the preview signal p(s) = pb e^{Lambda (tau - s)}.
// In the 2n coordinates w(s) = [c e^{Lambda s}; pb e^{Lambda (tau - s)}] every output is a
// fixed map o = Z w, Z = [Ox V, Ox V MI + Or U'], the same on all intervals. So Build
// accumulates only K = integral of w w^H, elementwise (c c^H Wff, c pb^H Wfb, pb pb^H Wff per
// interval: n^2 work), and Gramian projects it once, Re(Z K Z^H): no n^3 product per interval
// (the modal accumulators V MI diag(pb) ... formed on every interval were half of Build).
template <int N>
struct SpectralImpl {
  static constexpr int N2 = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N;
  using Mat = Eigen::Matrix<cd, N, N>;
  using Vec = Eigen::Matrix<cd, N, 1>;
  ModalDecomposition modes;
  Mat V, U;
  Eigen::Matrix<double, N, N> Vr, Vi, VMIr, VMIi;  // the real and imaginary parts of V, V MI
  Eigen::Matrix<double, N2, N2> Kr, Ki;  // integral of w w^H (Hermitian): its parts

  // `known`: the decomposition of loop.Ac if the caller has it.
  void Build(const PreviewClosedLoop& loop, std::vector<RoadStepHit> hits,
             ModalDecomposition* known = nullptr) {
    const Eigen::Index n = loop.Ac.rows();
    std::sort(hits.begin(), hits.end(),
              [](const RoadStepHit& a, const RoadStepHit& b) { return a.time < b.time; });
    if (known) {
      modes = std::move(*known);
    } else {
      try {
        modes = Diagonalize(loop.Ac);
      } catch (const SolverError& e) {
        throw SolverError(std::string("response: closed loop: ") + e.what(), e.reason());
      }
    }
    const Eigen::VectorXcd& lambda = modes.lambda;
    CheckStable(lambda);
    V = modes.V;
    U = modes.U;
    // Modal form: q = U x, x = V q; r = U' p, p_m(t) = sum_i e^{lambda_m (T_i - t)} beta_im.
    // N = G R^-1 G' has rank m (2 for the half car): factor it so M costs n^2 m, not n^3.
    Mat MI = ModalControlMatrix<N>(U, loop.N);
    for (Eigen::Index m = 0; m < n; ++m) {
      for (Eigen::Index k = 0; k < n; ++k) MI(k, m) /= lambda[k] + lambda[m];
    }
    const Mat VMI = ComplexProduct<N>(V, MI);
    Vr = V.real();
    Vi = V.imag();
    VMIr = VMI.real();
    VMIi = VMI.imag();
    Eigen::Matrix<cd, N2, N2> K = Eigen::Matrix<cd, N2, N2>::Zero(2 * n, 2 * n);
    auto Kff = K.topLeftCorner(n, n), Kfb = K.topRightCorner(n, n), Kbb = K.bottomRightCorner(n, n);
    const std::vector<Vec> beta = PreviewBetas<Vec>(hits, V, loop.S);
    const Eigen::VectorXi conjugate = ConjugateModes(modes);
    Vec q = Vec::Zero(n);
    double t_a = 0.0;
    size_t next = JumpsAtStart(hits, U, q);
    Vec e_tau(n), c(n), pb(n);
    Mat Wff(n, n), Wfb(n, n);
    while (next < hits.size()) {
      const double t_b = hits[next].time;
      const double tau = t_b - t_a;
      if (tau > 0.0) {
        PreviewCoefficients(hits, next, beta, lambda, t_b, pb);
        for (Eigen::Index m = 0; m < n; ++m) e_tau[m] = std::exp(lambda[m] * tau);
        // Particular solution of q' = Lambda q - M p: q_k = sum_m X_km e^{lambda_m (t_b - t)},
        // X = MI diag(pb).
        c = q - MI * pb.cwiseProduct(e_tau);
        IntervalIntegrals(lambda, e_tau, tau, conjugate, Wff, Wfb);
        // Forward-forward and backward-backward (Wbb = Wff), Hermitian: the lower triangle;
        // forward-backward: the columns of one mode of each conjugate pair.
        for (Eigen::Index l = 0; l < n; ++l) {
          const cd cl = std::conj(c[l]), pl = std::conj(pb[l]);
          for (Eigen::Index j = l; j < n; ++j) {
            Kff(j, l) += c[j] * cl * Wff(j, l);
            Kbb(j, l) += pb[j] * pl * Wff(j, l);
          }
          if (conjugate[l] < l) continue;
          for (Eigen::Index j = 0; j < n; ++j) Kfb(j, l) += c[j] * pl * Wfb(j, l);
        }
        q = e_tau.cwiseProduct(c) + MI * pb;
      }
      while (next < hits.size() && hits[next].time <= t_b) {
        q += U * hits[next].jump.cast<cd>();
        ++next;
      }
      t_a = t_b;
    }
    // Tail: q(s) = e^{Lambda s} q_a, integral of e^{(lambda_j + conj lambda_l) s} = -1/(...).
    for (Eigen::Index l = 0; l < n; ++l) {
      for (Eigen::Index j = l; j < n; ++j) {
        Kff(j, l) -= q[j] * std::conj(q[l]) / (lambda[j] + std::conj(lambda[l]));
      }
    }
    // The parts not accumulated: Kff and Kbb are Hermitian; c, pb and the interval
    // integrals are conjugate-symmetric (the conjugate mode's entry is the conjugate), so
    // Kfb(conj j, conj l) = conj Kfb(j, l).
    for (Eigen::Index l = 0; l < n; ++l) {
      for (Eigen::Index j = l + 1; j < n; ++j) {
        Kff(l, j) = std::conj(Kff(j, l));
        Kbb(l, j) = std::conj(Kbb(j, l));
      }
      if (conjugate[l] < l) {
        for (Eigen::Index j = 0; j < n; ++j) Kfb(j, l) = std::conj(Kfb(conjugate[j], conjugate[l]));
      }
    }
    K.bottomLeftCorner(n, n) = K.topRightCorner(n, n).adjoint();
    Kr = K.real();
    Ki = K.imag();
  }

  // P output rows (fixed for the fixed point's four stroke statistics, else Dynamic).
  template <int P>
  Eigen::MatrixXd ProjectK(const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                           const Eigen::Ref<const Eigen::MatrixXd>& Or) const {
    const Eigen::Index n = V.rows(), p = Ox.rows();
    // Z = [Ox V, Ox V MI + Or U'] = A + iB, in real arithmetic throughout (K = Kr + i Ki,
    // Kr symmetric, Ki antisymmetric): Re(Z K Z^H) = (A Kr - B Ki) A' + (A Ki + B Kr) B'.
    // Outputs without a preview part (all but the control forces and accelerations) skip
    // the Or term.
    // Fixed P: lazy (coefficient-based) products, where Eigen's blocked kernel costs more
    // than it saves; dynamic P: the blocked kernel.
    auto times = [](const auto& a, const auto& b) {
      if constexpr (P == Eigen::Dynamic) {
        return a * b;
      } else {
        return a.lazyProduct(b);
      }
    };
    using Rows = Eigen::Matrix<double, P, N2>;
    const Eigen::Matrix<double, P, N> O = Ox;
    Rows A(p, 2 * n), B(p, 2 * n);
    A.leftCols(n).noalias() = times(O, Vr);
    B.leftCols(n).noalias() = times(O, Vi);
    A.rightCols(n).noalias() = times(O, VMIr);
    B.rightCols(n).noalias() = times(O, VMIi);
    if (Or.cwiseAbs().maxCoeff() > 0.0) {
      const Eigen::Matrix<double, P, N> R = Or;
      const Eigen::Matrix<double, N, N> Ut_re = U.real().transpose(), Ut_im = U.imag().transpose();
      A.rightCols(n).noalias() += times(R, Ut_re);
      B.rightCols(n).noalias() += times(R, Ut_im);
    }
    Rows L(p, 2 * n), M(p, 2 * n);
    L.noalias() = times(A, Kr);
    L.noalias() -= times(B, Ki);
    M.noalias() = times(A, Ki);
    M.noalias() += times(B, Kr);
    Eigen::Matrix<double, P, P> out(p, p);
    out.noalias() = times(L, A.transpose());
    out.noalias() += times(M, B.transpose());
    return 0.5 * (out + out.transpose());
  }

  Eigen::MatrixXd Gramian(const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                          const Eigen::Ref<const Eigen::MatrixXd>& Or) const {
    return Ox.rows() == 4 && N != Eigen::Dynamic ? ProjectK<4>(Ox, Or)
                                                 : ProjectK<Eigen::Dynamic>(Ox, Or);
  }
};

struct SpectralStepResponse::Impl {
  // Exactly one is used, chosen by the state dimension.
  std::unique_ptr<SpectralImpl<10>> fixed;
  std::unique_ptr<SpectralImpl<Eigen::Dynamic>> dynamic;

  void Build(const PreviewClosedLoop& loop, const std::vector<RoadStepHit>& hits,
             ModalDecomposition* known) {
    if (loop.Ac.rows() == 10) {
      fixed = std::make_unique<SpectralImpl<10>>();
      fixed->Build(loop, hits, known);
    } else {
      dynamic = std::make_unique<SpectralImpl<Eigen::Dynamic>>();
      dynamic->Build(loop, hits, known);
    }
  }
};

SpectralStepResponse::SpectralStepResponse(const PreviewClosedLoop& loop,
                                           const std::vector<RoadStepHit>& hits)
    : impl_(std::make_unique<Impl>()) {
  impl_->Build(loop, hits, nullptr);
}

SpectralStepResponse::SpectralStepResponse(const PreviewClosedLoop& loop,
                                           const std::vector<RoadStepHit>& hits,
                                           ModalDecomposition modes)
    : impl_(std::make_unique<Impl>()) {
  impl_->Build(loop, hits, &modes);
}

SpectralStepResponse::~SpectralStepResponse() = default;
SpectralStepResponse::SpectralStepResponse(SpectralStepResponse&&) noexcept = default;
SpectralStepResponse& SpectralStepResponse::operator=(SpectralStepResponse&&) noexcept = default;

Eigen::MatrixXd SpectralStepResponse::Gramian(const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Or) const {
  return impl_->fixed ? impl_->fixed->Gramian(Ox, Or) : impl_->dynamic->Gramian(Ox, Or);
}

const Eigen::VectorXcd& SpectralStepResponse::eigenvalues() const {
  return modes().lambda;
}

const ModalDecomposition& SpectralStepResponse::modes() const {
  return impl_->fixed ? impl_->fixed->modes : impl_->dynamic->modes;
}

Eigen::MatrixXd ProjectedSpectralGramian(const PreviewClosedLoop& loop,
                                         std::vector<RoadStepHit> hits,
                                         const ModalDecomposition& modes,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Or) {
  return internal::RecordedProjectedSpectralGramian(loop, std::move(hits), modes, Ox, Or, nullptr);
}

namespace internal {

namespace {

// The record's order of the hits: by time, the unpreviewed first where times are equal (the
// value's order too, where a previewed hit at t = 0 jumps at the start like the others).
std::vector<std::size_t> RecordOrder(const std::vector<RoadStepHit>& hits) {
  std::vector<std::size_t> order(hits.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (hits[a].time != hits[b].time) return hits[a].time < hits[b].time;
    return !hits[a].previewed && hits[b].previewed;
  });
  return order;
}

}  // namespace

Eigen::MatrixXd RecordedProjectedSpectralGramian(const PreviewClosedLoop& loop,
                                                 std::vector<RoadStepHit> hits,
                                                 const ModalDecomposition& modes,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                                 ProjectedGramianRecord* record) {
  using CM = Eigen::MatrixXcd;
  using CV = Eigen::VectorXcd;
  using RM = Eigen::MatrixXd;
  const Eigen::Index n = loop.Ac.rows(), p = Ox.rows();
  {
    const std::vector<std::size_t> order = RecordOrder(hits);
    std::vector<RoadStepHit> sorted;
    sorted.reserve(hits.size());
    for (std::size_t i : order) sorted.push_back(std::move(hits[i]));
    hits = std::move(sorted);
    if (record) record->order = order;
  }
  const CV& lambda = modes.lambda;
  CheckStable(lambda);
  const CM& V = modes.V;
  const CM& U = modes.U;
  // A real state's conjugate modes have conjugate outputs o_j(s) = Ox v_j u_j x(s) (and
  // preview parts): for a simple eigenvalue however v_j is scaled, for a repeated one (the
  // two identical Wk filters) because the decompositions list conjugate eigenvectors for
  // conjugate eigenvalues (FromRealBasis). So the sums over mode pairs (j, l) below run over
  // one mode l of each pair (`first`, weight 2) and the real modes (weight 1), and take the
  // real part; the other columns of B are conjugates too.
  const Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> conjugate = ConjugateEigenvalues(lambda);
  std::vector<Eigen::Index> first;
  for (Eigen::Index l = 0; l < n; ++l) {
    if (conjugate[l] >= l) first.push_back(l);
  }
  const Eigen::Index r = static_cast<Eigen::Index>(first.size());
  Eigen::VectorXd weight(r);
  for (Eigen::Index i = 0; i < r; ++i) weight[i] = conjugate[first[i]] == first[i] ? 1.0 : 2.0;
  // Outputs o = Ox x + Or r with x = V q and r = U' p: o = OxV q + OrU p.
  // Real times complex as two real products (a lazy mixed product with the transpose was
  // a fifth of the call).
  // The n x n work matrices stay with the thread: allocated and freed on every call they
  // took the heap past glibc's trim threshold, and the page faults of regrowing it cost
  // about as much as the arithmetic (measured: 190 against 120 us per call at n = 32).
  thread_local struct {
    CM inverse_sum, X, Wff, Wfb, M, Wff_first, Wfb_first, X_first;
    RM V_re, V_im, Ut_re, Ut_im;
  } work;
  CM OxV(p, n), OrU(p, n);
  work.V_re = V.real();
  work.V_im = V.imag();
  work.Ut_re = U.real().transpose();
  work.Ut_im = U.imag().transpose();
  OxV.real() = Ox * work.V_re;
  OxV.imag() = Ox * work.V_im;
  OrU.real() = Or * work.Ut_re;
  OrU.imag() = Or * work.Ut_im;
  work.M = ModalControlMatrix<Eigen::Dynamic>(U, loop.N);
  const CM& M = work.M;
  CM& inverse_sum = work.inverse_sum;  // 1 / (lambda_k + lambda_m)
  inverse_sum.resize(n, n);
  for (Eigen::Index m = 0; m < n; ++m) {
    for (Eigen::Index k = 0; k < n; ++k) inverse_sum(k, m) = 1.0 / (lambda[k] + lambda[m]);
  }
  const std::vector<CV> beta = PreviewBetas<CV>(hits, V, loop.S);
  if (record) {
    ProjectedGramianRecord& r = *record;
    r.time.resize(hits.size());
    r.previewed.resize(hits.size());
    r.jump.resize(hits.size());
    for (size_t i = 0; i < hits.size(); ++i) {
      r.time[i] = hits[i].time;
      r.previewed[i] = hits[i].previewed;
      r.jump[i] = U * hits[i].jump.cast<cd>();
    }
    r.beta = beta;
    r.lambda = lambda;
    r.OxV = OxV;
    r.OrU = OrU;
    r.MI = M.cwiseProduct(inverse_sum);
    r.intervals.clear();
    // A previewed hit at t = 0 ends an interval of zero length after the unpreviewed hits at
    // t = 0: e = 1, W_ff = W_fb = 0, and the state it leaves is the one it found.
    r.jumps_at_start = 0;
    CV q0 = CV::Zero(n);
    while (r.jumps_at_start < hits.size() && hits[r.jumps_at_start].time <= 0.0 &&
           !hits[r.jumps_at_start].previewed) {
      q0 += r.jump[r.jumps_at_start++];
    }
    const size_t k0 = r.jumps_at_start;
    if (k0 < hits.size() && hits[k0].time <= 0.0) {
      ProjectedGramianRecord::Interval z;
      z.end = k0;
      z.pb = CV::Zero(n);
      for (size_t i = k0; i < hits.size(); ++i) {
        if (!hits[i].previewed) continue;
        for (Eigen::Index m = 0; m < n; ++m) z.pb[m] += std::exp(lambda[m] * hits[i].time) * beta[i][m];
      }
      z.e = CV::Ones(n);
      z.c = q0 - r.MI * z.pb;
      z.F = OxV * z.c.asDiagonal();
      z.B = (OxV * r.MI + OrU) * z.pb.asDiagonal();
      z.Wff = CM::Zero(n, n);
      z.Wfb = CM::Zero(n, n);
      r.intervals.push_back(std::move(z));
    }
  }
  CV q = CV::Zero(n);
  double t_a = 0.0;
  size_t next = JumpsAtStart(hits, U, q);
  RM G = RM::Zero(p, p);
  CV e_tau(n), c(n), pb(n);
  CM& X = work.X;
  CM& Wff = work.Wff;
  CM& Wfb = work.Wfb;
  X.resize(n, n);
  Wff.resize(n, n);
  Wfb.resize(n, n);
  // Re(P diag(weight) Q^H) over the columns `first` of Q (P already restricted to them).
  auto weighted_real = [&](const CM& P, const CM& Q_first) {
    return RM((P * weight.asDiagonal()).lazyProduct(Q_first.adjoint()).real());
  };
  CM F(p, n), F_first(p, r), B(p, n), B_first(p, r);
  while (next < hits.size()) {
    const double t_b = hits[next].time;
    const double tau = t_b - t_a;
    if (tau > 0.0) {
      PreviewCoefficients(hits, next, beta, lambda, t_b, pb);
      for (Eigen::Index m = 0; m < n; ++m) e_tau[m] = std::exp(lambda[m] * tau);
      // As in SpectralImpl::Build: q(s) = e^{Lambda s} c + X e^{Lambda (tau - s)} 1.
      X = M.cwiseProduct(inverse_sum) * pb.asDiagonal();
      c = q - X * e_tau;
      // o(s) = F e^{Lambda s} 1 + B e^{Lambda (tau - s)} 1.
      // The products with p rows are lazy: Eigen's blocked kernel costs more than it saves
      // at p = 3.
      F = OxV * c.asDiagonal();
      work.X_first = X(Eigen::all, first);
      B_first = OxV.lazyProduct(work.X_first);
      for (Eigen::Index i = 0; i < r; ++i) B_first.col(i) += OrU.col(first[i]) * pb[first[i]];
      for (Eigen::Index i = 0; i < r; ++i) {
        B.col(first[i]) = B_first.col(i);
        if (conjugate[first[i]] != first[i]) B.col(conjugate[first[i]]) = B_first.col(i).conjugate();
      }
      F_first = F(Eigen::all, first);
      IntervalIntegrals(lambda, e_tau, tau, conjugate, Wff, Wfb);
      work.Wff_first = Wff(Eigen::all, first);
      work.Wfb_first = Wfb(Eigen::all, first);
      const CM FWfb = F.lazyProduct(work.Wfb_first), FWff = F.lazyProduct(work.Wff_first),
               BWff = B.lazyProduct(work.Wff_first);
      const RM cross = weighted_real(FWfb, B_first);
      G += weighted_real(FWff, F_first);
      G += weighted_real(BWff, B_first);
      G += cross + cross.transpose();
      if (record) {
        ProjectedGramianRecord::Interval r;
        r.end = next;
        r.t_a = t_a;
        r.t_b = t_b;
        r.pb = pb;
        r.e = e_tau;
        r.c = c;
        r.F = F;
        r.B = B;
        r.Wff = Wff;
        r.Wfb = Wfb;
        record->intervals.push_back(std::move(r));
      }
      q = e_tau.cwiseProduct(c) + X.rowwise().sum();
    }
    while (next < hits.size() && hits[next].time <= t_b) {
      q += U * hits[next].jump.cast<cd>();
      ++next;
    }
    t_a = t_b;
  }
  // Tail: o(s) = OxV e^{Lambda s} q, integral of e^{(lambda_j + conj lambda_l) s} = -1/(...).
  F = OxV * q.asDiagonal();
  CM& tail = work.Wff_first;
  tail.resize(n, r);
  for (Eigen::Index i = 0; i < r; ++i) {
    const cd ll = std::conj(lambda[first[i]]);
    for (Eigen::Index j = 0; j < n; ++j) tail(j, i) = -1.0 / (lambda[j] + ll);
  }
  F_first = F(Eigen::all, first);
  G += weighted_real(F.lazyProduct(tail), F_first);
  if (record) record->q_tail = q;
  return 0.5 * (G + G.transpose());
}

}  // namespace internal

Eigen::MatrixXd SpectralStepResponseGramian(const PreviewClosedLoop& loop,
                                            const std::vector<RoadStepHit>& hits,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Or) {
  return SpectralStepResponse(loop, hits).Gramian(Ox, Or);
}

}  // namespace halfcar
