#include "response/step_response_tangent.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "numerics/complex_product.h"
#include "numerics/modal_sensitivity.h"

namespace halfcar {

namespace internal {

std::complex<double> Phi1Derivative(std::complex<double> y) {
  // phi1'(y) = sum_j (j + 1) y^j / (j + 2)!; the closed form (e^y (y - 1) + 1) / y^2 cancels
  // for small |y| (it is the difference of two O(1) terms).
  if (std::norm(y) < 0.25) {  // |y| < 0.5 without hypot's cost
    std::complex<double> sum = 0.0, power = 1.0;
    double factorial = 2.0;  // (j + 2)!
    for (int j = 0; j < 18; ++j) {
      sum += (j + 1.0) / factorial * power;
      power *= y;
      factorial *= j + 3.0;
    }
    return sum;
  }
  return (std::exp(y) * (y - 1.0) + 1.0) / (y * y);
}

DividedDifferencePartials ExpDividedDifferencePartials(std::complex<double> a,
                                                       std::complex<double> b, double tau,
                                                       std::complex<double> ea,
                                                       std::complex<double> eb) {
  // W(a, b) is symmetric; factor on the slower-decaying exponent a (Re a >= Re b):
  // W = e^{a tau} tau phi1(y), y = (b - a) tau, every factor bounded.
  const bool swap = a.real() < b.real();
  if (swap) {
    std::swap(a, b);
    ea = eb;
  }
  const std::complex<double> y = (b - a) * tau;
  const std::complex<double> p1 = Phi1(y), dp1 = Phi1Derivative(y);
  DividedDifferencePartials r;
  r.value = ea * tau * p1;
  r.da = tau * tau * ea * (p1 - dp1);
  r.db = tau * tau * ea * dp1;
  r.dtau = ea * ((1.0 + a * tau) * p1 + y * dp1);
  if (swap) std::swap(r.da, r.db);
  return r;
}

DividedDifferencePartials ExpDividedDifferencePartials(std::complex<double> a,
                                                       std::complex<double> b, double tau) {
  const std::complex<double> e = std::exp((a.real() < b.real() ? b : a) * tau);
  return ExpDividedDifferencePartials(a, b, tau, e, e);
}

}  // namespace internal

namespace {

using cd = std::complex<double>;

// Hermitian part of a real part, as the Gramians keep it.
template <typename M>
Eigen::MatrixXd SymmetricReal(const M& Z) {
  const Eigen::MatrixXd R = Z.real();
  return 0.5 * (R + R.transpose());
}

}  // namespace

// Fixed-size storage for the half car (n = 10) keeps the many small complex products
// unrolled and in real arithmetic (ComplexProduct); other sizes use dynamic matrices.
struct StepResponseTangent::Impl {
  virtual ~Impl() = default;
  virtual int directions() const = 0;
  virtual Eigen::MatrixXd StateOutputTangent(int k, const Eigen::Ref<const Eigen::MatrixXd>& O) const = 0;
  virtual StepResponseGramians Combined(const Eigen::Ref<const Eigen::VectorXd>& w) const = 0;
  StepResponseGramians value;
};

namespace {

template <int N>
struct TangentImpl final : StepResponseTangent::Impl {
  using Mat = Eigen::Matrix<cd, N, N>;
  using Vec = Eigen::Matrix<cd, N, 1>;
  using RMat = Eigen::Matrix<double, N, N>;

  Mat V, U;
  // Per direction, the Gramians' change in the modal frame with the basis change absorbed:
  // dPxx = Re(V Txx V^H), dPxr = Re(V Txr conj(U)), dPrr = Re(U' Trr conj(U)).
  std::vector<Mat> Txx, Txr, Trr;
  bool state_only = false;
  // Per-direction work of Build, kept with the object: the thread reuses it (StepResponseTangent
  // keeps a spare), since allocating about 200 kB afresh on every call took glibc's heap past
  // its trim threshold and back, and the page faults cost a quarter of the sensitivities.
  std::vector<Eigen::Matrix<cd, N, 1>> dl;
  std::vector<Mat> C, dM, dMxx, dMxr, dMrr;
  std::vector<std::vector<Vec>> dbeta;
  std::vector<std::vector<double>> dtime;
  std::vector<Vec> beta, dq, ahead;
  std::vector<double> dt_a;

  static Mat Product(const Mat& A, const Mat& B) { return ComplexProduct<N>(A, B); }

  int directions() const override { return static_cast<int>(Txx.size()); }

  Eigen::MatrixXd StateOutputTangent(int k, const Eigen::Ref<const Eigen::MatrixXd>& O) const override {
    const Eigen::MatrixXcd OV = O.cast<cd>() * V;
    return SymmetricReal(OV * Txx[static_cast<std::size_t>(k)] * OV.adjoint());
  }

  StepResponseGramians Combined(const Eigen::Ref<const Eigen::VectorXd>& w) const override {
    const Eigen::Index n = V.rows();
    Mat xx = Mat::Zero(n, n), xr = Mat::Zero(n, n), rr = Mat::Zero(n, n);
    for (std::size_t k = 0; k < Txx.size(); ++k) {
      const double c = w[static_cast<Eigen::Index>(k)];
      if (c == 0.0) continue;
      xx += c * Txx[k];
      if (state_only) continue;
      xr += c * Txr[k];
      rr += c * Trr[k];
    }
    const Mat Uc = U.conjugate();
    StepResponseGramians g;
    g.Pxx = SymmetricReal(Product(V, Product(xx, Mat(V.adjoint()))));
    if (state_only) return g;
    g.Pxr = Product(V, Product(xr, Uc)).real();
    g.Prr = SymmetricReal(Product(Mat(U.transpose()), Product(rr, Uc)));
    return g;
  }

  void Build(const PreviewClosedLoop& loop, const ModalDecomposition& modes,
             const std::vector<RoadStepHit>& hits_in,
             const std::vector<ClosedLoopTangent>& directions, bool state_only_in) {
    state_only = state_only_in;
    const Eigen::Index n = loop.Ac.rows();
    const std::size_t P = directions.size();
    // Hits in time order; the directions' hit times permuted alike.
    std::vector<std::size_t> order(hits_in.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return hits_in[a].time < hits_in[b].time;
    });
    std::vector<RoadStepHit> hits;
    for (std::size_t i : order) hits.push_back(hits_in[i]);

    const Eigen::VectorXcd& lambda = modes.lambda;
    const Eigen::VectorXi conjugate = ConjugateModes(modes);
    V = modes.V;
    U = modes.U;
    const Mat Nc = loop.N.cast<cd>();
    const Mat Ut = U.transpose();
    const Mat M = Product(Product(U, Nc), Ut);
    const bool controlled = loop.N.cwiseAbs().maxCoeff() > 0.0;
    const bool symmetric_N = (loop.N - loop.N.transpose()).norm() <= 1e-12 * loop.N.norm();
    beta.resize(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].previewed) beta[i] = V.transpose() * (loop.S * hits[i].jump).template cast<cd>();
    }

    // Per direction: the modes' change (dlambda, dV = V C, dU = -C U) and what it makes of
    // M = U N U' and beta_i = V' S d_i.
    dl.resize(P);
    C.resize(P);
    dM.resize(P);
    dbeta.resize(P);
    dtime.resize(P);
    for (std::size_t p = 0; p < P; ++p) {
      dbeta[p].resize(hits.size());
      dtime[p].resize(hits.size());
    }
    for (std::size_t p = 0; p < P; ++p) {
      const Mat F = Product(U, RealComplexProduct<N>(RMat(directions[p].dAc), V));
      dl[p] = F.diagonal();
      C[p].setZero(n, n);
      for (Eigen::Index k = 0; k < n; ++k) {
        for (Eigen::Index j = 0; j < n; ++j) {
          if (j != k) C[p](j, k) = F(j, k) / (lambda[k] - lambda[j]);
        }
      }
      if (controlled) {
        // dM = U dN U' - C M - M C'; for a symmetric N (the closed loop's B R^-1 B'),
        // M C' = (C M)'. An augmented system's N is not symmetric.
        const Mat CM = Product(C[p], M);
        const Mat MCt = symmetric_N ? Mat(CM.transpose()) : Product(M, Mat(C[p].transpose()));
        // N = B R^-1 B' changes only with the masses, the geometry and the control weights
        // (not with the Bouc-Wen coefficients of the fixed point's Jacobian): no product
        // for dN = 0.
        if (directions[p].dN.cwiseAbs().maxCoeff() > 0.0) {
          dM[p] = Product(ComplexRealProduct<N>(U, RMat(directions[p].dN)), Ut) - CM - MCt;
        } else {
          dM[p] = -CM - MCt;
        }
      } else {
        dM[p].setZero(n, n);
      }
      for (std::size_t i = 0; i < hits.size(); ++i) {
        dtime[p][i] = directions[p].dtime[order[i]];
        if (hits[i].previewed) {
          dbeta[p][i] = C[p].transpose() * beta[i] +
                        V.transpose() * (directions[p].dS * hits[i].jump).template cast<cd>();
        }
      }
    }

    Mat Mxx = Mat::Zero(n, n), Mxr = Mat::Zero(n, n), Mrr = Mat::Zero(n, n);
    dMxx.resize(P);
    dMxr.resize(P);
    dMrr.resize(P);
    for (std::size_t p = 0; p < P; ++p) {
      dMxx[p].setZero(n, n);
      dMxr[p].setZero(n, n);
      dMrr[p].setZero(n, n);
    }
    Vec q = Vec::Zero(n);
    dq.resize(P);
    for (std::size_t p = 0; p < P; ++p) dq[p].setZero(n);
    auto jump = [&](std::size_t i) {
      const Vec Ud = U * hits[i].jump.template cast<cd>();
      q += Ud;
      for (std::size_t p = 0; p < P; ++p) dq[p] -= C[p] * Ud;  // dU d = -C U d
    };
    std::size_t next = 0;
    // Unpreviewed hits at t = 0 jump the state at once; a previewed one at t = 0 first gets its
    // (empty) preview interval, whose length can still change.
    while (next < hits.size() && hits[next].time <= 0.0 && !hits[next].previewed) jump(next++);
    double t_a = 0.0;
    dt_a.assign(P, 0.0);

    Vec pb(n), e(n), c(n), dpb(n), de(n), dc(n);
    ahead.resize(hits.size());
    for (Vec& a : ahead) a.resize(n);
    Mat X(n, n), Wff(n, n), Wfb(n, n), Wff_a(n, n), Wff_tau(n, n), Wfb_a(n, n), Wfb_b(n, n),
        Wfb_tau(n, n), dX(n, n), dWff(n, n), dWfb(n, n);
    while (next < hits.size()) {
      const double t_b = hits[next].time;
      const double tau = t_b - t_a;
      // On [t_a, t_b) the modal state is q_k(t) = c_k e^{lambda_k (t - t_a)} +
      // sum_m X_km e^{lambda_m (t_b - t)}, the backward part driven by the previewed hits ahead.
      // e^{lambda_m (T_i - t_b)} of the previewed hits ahead, for pb and every direction's dpb.
      pb.setZero();
      for (std::size_t i = next; i < hits.size(); ++i) {
        if (!hits[i].previewed) continue;
        for (Eigen::Index m = 0; m < n; ++m) {
          ahead[i][m] = std::exp(lambda[m] * (hits[i].time - t_b));
          pb[m] += ahead[i][m] * beta[i][m];
        }
      }
      for (Eigen::Index m = 0; m < n; ++m) e[m] = std::exp(lambda[m] * tau);
      for (Eigen::Index m = 0; m < n; ++m) {
        for (Eigen::Index k = 0; k < n; ++k) X(k, m) = M(k, m) * pb[m] / (lambda[k] + lambda[m]);
      }
      c = q - X * e;
      // The integrals and their partials where they are not mirrors: W_ff is Hermitian
      // (lambda_l + conj lambda_j is the conjugate of lambda_j + conj lambda_l), and an
      // entry of W_fb of the conjugate modes (conj j, conj l) is the conjugate one, as are
      // the partials (W has real Taylor coefficients). Conjugating is exact in floating
      // point, so the mirrors are the bits a direct evaluation gives.
      for (Eigen::Index l = 0; l < n; ++l) {
        const cd ll = std::conj(lambda[l]);
        for (Eigen::Index j = l; j < n; ++j) {
          const auto ff = internal::ExpDividedDifferencePartials(lambda[j] + ll, 0.0, tau);
          Wff(j, l) = ff.value, Wff_a(j, l) = ff.da, Wff_tau(j, l) = ff.dtau;
          if (j == l) continue;
          Wff(l, j) = std::conj(ff.value), Wff_a(l, j) = std::conj(ff.da),
          Wff_tau(l, j) = std::conj(ff.dtau);
        }
        if (conjugate[l] < l) {
          for (Eigen::Index j = 0; j < n; ++j) {
            const Eigen::Index cj = conjugate[j], cl = conjugate[l];
            Wfb(j, l) = std::conj(Wfb(cj, cl)), Wfb_a(j, l) = std::conj(Wfb_a(cj, cl));
            Wfb_b(j, l) = std::conj(Wfb_b(cj, cl)), Wfb_tau(j, l) = std::conj(Wfb_tau(cj, cl));
          }
          continue;
        }
        // e^{lambda tau} is at hand for both exponents (e^{conj lambda tau} = conj e_l).
        for (Eigen::Index j = 0; j < n; ++j) {
          const auto fb = internal::ExpDividedDifferencePartials(lambda[j], ll, tau, e[j],
                                                                 std::conj(e[l]));
          Wfb(j, l) = fb.value, Wfb_a(j, l) = fb.da, Wfb_b(j, l) = fb.db, Wfb_tau(j, l) = fb.dtau;
        }
      }
      const Mat Xh = X.adjoint();
      const Mat XWff = Product(X, Wff);
      const Mat WffXh = XWff.adjoint();  // Wff is Hermitian
      const Mat CWfb = c.asDiagonal() * Wfb;
      const Mat CWfbXh = Product(CWfb, Xh);
      const Mat XWffCWfb = XWff + CWfb;
      Mxx += Product(X, WffXh) + CWfbXh + CWfbXh.adjoint();
      Mxx.array() += (c * c.adjoint()).array() * Wff.array();
      if (!state_only) {
        Mxr.array() += XWffCWfb.array().rowwise() * pb.adjoint().array();
        Mrr.array() += (pb * pb.adjoint()).array() * Wff.array();
      }

      for (std::size_t p = 0; p < P; ++p) {
        const Eigen::Matrix<cd, N, 1>& dlp = dl[p];
        const double dt_b = dtime[p][next];
        const double dtau = dt_b - dt_a[p];
        dpb.setZero();
        for (std::size_t i = next; i < hits.size(); ++i) {
          if (!hits[i].previewed) continue;
          const double s = hits[i].time - t_b, ds = dtime[p][i] - dt_b;
          for (Eigen::Index m = 0; m < n; ++m) {
            dpb[m] += ahead[i][m] * ((dlp[m] * s + lambda[m] * ds) * beta[i][m] + dbeta[p][i][m]);
          }
        }
        for (Eigen::Index m = 0; m < n; ++m) de[m] = e[m] * (dlp[m] * tau + lambda[m] * dtau);
        for (Eigen::Index m = 0; m < n; ++m) {
          for (Eigen::Index k = 0; k < n; ++k) {
            dX(k, m) = (dM[p](k, m) * pb[m] + M(k, m) * dpb[m] - X(k, m) * (dlp[k] + dlp[m])) /
                       (lambda[k] + lambda[m]);
          }
        }
        dc = dq[p] - dX * e - X * de;
        for (Eigen::Index l = 0; l < n; ++l) {
          const cd dll = std::conj(dlp[l]);
          for (Eigen::Index j = 0; j < n; ++j) {
            dWff(j, l) = Wff_a(j, l) * (dlp[j] + dll) + Wff_tau(j, l) * dtau;
            dWfb(j, l) = Wfb_a(j, l) * dlp[j] + Wfb_b(j, l) * dll + Wfb_tau(j, l) * dtau;
          }
        }
        // d(X Wff X^H + C Wfb X^H + (C Wfb X^H)^H) = Z + Z^H + Y + Y^H with
        // Z = (dX Wff + X dWff / 2 + dC Wfb + C dWfb) X^H and Y = C Wfb dX^H (dWff is
        // Hermitian like Wff, so X dWff X^H is split evenly between Z and Z^H): four complex
        // products per direction and interval. The diagonal scalings go elementwise.
        const Mat dXWff = Product(dX, Wff);
        const Mat XdWff = Product(X, dWff);
        Mat dCWfb = c.asDiagonal() * dWfb;
        dCWfb += dc.asDiagonal() * Wfb;
        const Mat Z = Product(Mat(dXWff + 0.5 * XdWff + dCWfb), Xh);
        const Mat Y = Product(CWfb, Mat(dX.adjoint()));
        Mat& dxx = dMxx[p];
        dxx += Z + Z.adjoint() + Y + Y.adjoint();
        dxx.array() += (dc * c.adjoint() + c * dc.adjoint()).array() * Wff.array() +
                       (c * c.adjoint()).array() * dWff.array();
        if (!state_only) {
          const Mat dXWffCWfb = dXWff + XdWff + dCWfb;
          dMxr[p].array() += dXWffCWfb.array().rowwise() * pb.adjoint().array() +
                             XWffCWfb.array().rowwise() * dpb.adjoint().array();
          dMrr[p].array() += (dpb * pb.adjoint() + pb * dpb.adjoint()).array() * Wff.array() +
                             (pb * pb.adjoint()).array() * dWff.array();
        }
        dq[p] = de.cwiseProduct(c) + e.cwiseProduct(dc) + dX.rowwise().sum();
        dt_a[p] = dt_b;
      }
      q = e.cwiseProduct(c) + X.rowwise().sum();
      while (next < hits.size() && hits[next].time <= t_b) jump(next++);
      t_a = t_b;
    }
    // Tail: q(s) = e^{Lambda s} q_a, integral of e^{(lambda_j + conj lambda_l) s} = -1 / (...).
    for (Eigen::Index l = 0; l < n; ++l) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const cd s = lambda[j] + std::conj(lambda[l]);
        const cd qq = q[j] * std::conj(q[l]);
        Mxx(j, l) -= qq / s;
        for (std::size_t p = 0; p < P; ++p) {
          const cd dqq = dq[p][j] * std::conj(q[l]) + q[j] * std::conj(dq[p][l]);
          dMxx[p](j, l) -= dqq / s - qq * (dl[p][j] + std::conj(dl[p][l])) / (s * s);
        }
      }
    }

    const Mat Vh = V.adjoint(), Uc = U.conjugate();
    value.Pxx = SymmetricReal(Product(V, Product(Mxx, Vh)));
    if (!state_only) {
      value.Pxr = Product(V, Product(Mxr, Uc)).real();
      value.Prr = SymmetricReal(Product(Ut, Product(Mrr, Uc)));
    }
    // Absorb the basis change: dPxx = Re(V (C Mxx + dMxx + Mxx C^H) V^H), and alike with
    // dU = -C U for the r Gramians.
    Txx.resize(P);
    Txr.resize(P);
    Trr.resize(P);
    for (std::size_t p = 0; p < P; ++p) {
      const Mat CMxx = Product(C[p], Mxx);
      Txx[p] = CMxx + CMxx.adjoint() + dMxx[p];
      if (state_only) continue;
      Txr[p] = Product(C[p], Mxr) + dMxr[p] - Product(Mxr, Mat(C[p].conjugate()));
      const Mat CtMrr = Product(Mat(C[p].transpose()), Mrr);
      Trr[p] = dMrr[p] - CtMrr - CtMrr.adjoint();
    }
  }
};

}  // namespace

namespace {
// The thread's spare half-car implementation, with its work storage (see TangentImpl).
thread_local std::unique_ptr<TangentImpl<10>> spare_impl;
}  // namespace

StepResponseTangent::StepResponseTangent(const PreviewClosedLoop& loop,
                                         const ModalDecomposition& modes,
                                         const std::vector<RoadStepHit>& hits,
                                         const std::vector<ClosedLoopTangent>& directions,
                                         bool state_only) {
  if (loop.Ac.rows() == 10) {
    std::unique_ptr<TangentImpl<10>> impl =
        spare_impl ? std::move(spare_impl) : std::make_unique<TangentImpl<10>>();
    impl->Build(loop, modes, hits, directions, state_only);
    impl_ = std::move(impl);
  } else {
    auto impl = std::make_unique<TangentImpl<Eigen::Dynamic>>();
    impl->Build(loop, modes, hits, directions, state_only);
    impl_ = std::move(impl);
  }
}

StepResponseTangent::~StepResponseTangent() {
  if (auto* fixed = dynamic_cast<TangentImpl<10>*>(impl_.get()); fixed && !spare_impl) {
    impl_.release();
    spare_impl.reset(fixed);
  }
}
StepResponseTangent::StepResponseTangent(StepResponseTangent&&) noexcept = default;
StepResponseTangent& StepResponseTangent::operator=(StepResponseTangent&&) noexcept = default;

int StepResponseTangent::directions() const { return impl_->directions(); }
const StepResponseGramians& StepResponseTangent::value() const { return impl_->value; }
Eigen::MatrixXd StepResponseTangent::StateOutputTangent(
    int k, const Eigen::Ref<const Eigen::MatrixXd>& O) const {
  return impl_->StateOutputTangent(k, O);
}
StepResponseGramians StepResponseTangent::Combined(
    const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  return impl_->Combined(weights);
}

namespace {

// dW/da and dW/db of W(a, b, tau) = (e^{a tau} - e^{b tau}) / (a - b) from its value and the
// exponentials: (tau e^{a tau} - W) / (a - b) and (W - tau e^{b tau}) / (a - b), one division;
// near coinciding exponents (|a - b| tau < 1/2) the series of ExpDividedDifferencePartials.
struct ExponentPartials {
  cd da, db;
};
inline ExponentPartials PartialsFromValue(cd a, cd b, double tau, cd W, cd ea, cd eb) {
  const cd d = a - b;
  if (std::norm(d) * tau * tau < 0.25) {
    const internal::DividedDifferencePartials p = internal::ExpDividedDifferencePartials(a, b, tau, ea, eb);
    return {p.da, p.db};
  }
  const cd inverse = 1.0 / d;
  return {(tau * ea - W) * inverse, (W - tau * eb) * inverse};
}

// sum_a conj(X_aj) Y_aj for each column j < m.
Eigen::VectorXcd ColumnDots(const Eigen::MatrixXcd& X, const Eigen::MatrixXcd& Y, Eigen::Index m) {
  return (X.leftCols(m).conjugate().cwiseProduct(Y.leftCols(m))).colwise().sum().transpose();
}

}  // namespace

std::vector<ModalGramianGradient> ProjectedGramianAdjoint(
    const internal::ProjectedGramianRecord& r, const std::vector<Eigen::MatrixXd>& seeds,
    Eigen::Index m) {
  using CM = Eigen::MatrixXcd;
  using CV = Eigen::VectorXcd;
  const Eigen::Index n = r.lambda.size(), p = r.OxV.rows();
  const std::size_t hits = r.time.size(), K = seeds.size(), I = r.intervals.size();
  const CV& lambda = r.lambda;
  // Y = Ox V MI + Or U': the backward part is B = Y diag(pb) on every interval.
  const CM Y = r.OxV * r.MI.leftCols(m) + r.OrU.leftCols(m);

  std::vector<ModalGramianGradient> out(K);
  for (ModalGramianGradient& g : out) {
    g.lambda = CV::Zero(n);
    g.OxV = CM::Zero(p, n);
    g.OrU = CM::Zero(p, n);
    g.M = CM::Zero(n, n);
    g.beta.assign(hits, CV::Zero(n));
    g.jump.assign(hits, CV::Zero(n));
    g.time.assign(hits, 0.0);
  }
  std::vector<CV> qbar(K);
  std::vector<CM> MIbar(K, CM::Zero(n, m)), Ybar(K, CM::Zero(p, m));
  // In the record's order; mapped to the caller's at the end.
  std::vector<std::vector<CV>> betabar(K, std::vector<CV>(hits)), jumpbar(K, std::vector<CV>(hits));
  std::vector<std::vector<double>> timebar(K, std::vector<double>(hits, 0.0));
  for (std::size_t k = 0; k < K; ++k) {
    for (std::size_t i = 0; i < hits; ++i) {
      betabar[k][i] = CV::Zero(n);
      jumpbar[k][i] = CV::Zero(n);
    }
  }

  // The tail: G += F_T T F_T^H, F_T = OxV diag(q_T), T_jl = -1 / (lambda_j + conj lambda_l).
  {
    const CM F = r.OxV * r.q_tail.asDiagonal();
    CM T(n, n), T2conjT(n, m);
    for (Eigen::Index l = 0; l < n; ++l) {
      for (Eigen::Index j = 0; j < n; ++j) T(j, l) = -1.0 / (lambda[j] + std::conj(lambda[l]));
    }
    // d T_jl = T_jl^2 (d lambda_j + conj d lambda_l); (T2conjT)_lj = conj(T_jl^2).
    for (Eigen::Index j = 0; j < m; ++j) {
      for (Eigen::Index l = 0; l < n; ++l) T2conjT(l, j) = std::conj(T(j, l) * T(j, l));
    }
    const CM Phi = 2.0 * F * T;         // F bar = Gbar Phi (T is Hermitian)
    const CM Lambda = F * T2conjT;      // lambda bar_j = 2 sum_a conj(F_aj) (Gbar Lambda)_aj
    for (std::size_t k = 0; k < K; ++k) {
      const CM Fbar = seeds[k] * Phi;
      out[k].OxV += Fbar * r.q_tail.conjugate().asDiagonal();
      qbar[k] = ColumnDots(r.OxV, Fbar, n);
      out[k].lambda.head(m) += 2.0 * ColumnDots(F, seeds[k] * Lambda, m);
    }
  }

  for (std::size_t iv = I; iv-- > 0;) {
    const internal::ProjectedGramianRecord::Interval& v = r.intervals[iv];
    const double tau = v.t_b - v.t_a;
    // The hits that jump at the end of this interval, before the next one (or the tail).
    const std::size_t jump_end = iv + 1 < I ? r.intervals[iv + 1].end : hits;
    for (std::size_t k = 0; k < K; ++k) {
      for (std::size_t i = v.end; i < jump_end; ++i) jumpbar[k][i] += qbar[k];
    }
    // Partials of the interval integrals for the moving modes: W_ff(j, l) = W(lambda_j +
    // conj lambda_l, 0) in its first index (the second by Hermitian symmetry), W_fb(j, l) =
    // W(lambda_j, conj lambda_l) in both.
    CM WaConjT(n, m), WfbaConjT(m, m), Wfbb(n, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      for (Eigen::Index l = 0; l < n; ++l) {
        const cd a = lambda[j] + std::conj(lambda[l]);
        WaConjT(l, j) = std::conj(
            PartialsFromValue(a, 0.0, tau, v.Wff(j, l), v.e[j] * std::conj(v.e[l]), 1.0).da);
      }
    }
    for (Eigen::Index l = 0; l < m; ++l) {
      const cd b = std::conj(lambda[l]), eb = std::conj(v.e[l]);
      for (Eigen::Index j = 0; j < n; ++j) {
        const ExponentPartials d = PartialsFromValue(lambda[j], b, tau, v.Wfb(j, l), v.e[j], eb);
        Wfbb(j, l) = d.db;
        if (j < m) WfbaConjT(l, j) = std::conj(d.da);
      }
    }
    // Seed-independent parts: F bar = Gbar PhiF, B bar = Gbar PhiB, the eigenvalue terms and
    // the interval length's, whose seeds enter linearly.
    const CM Bm = v.B.leftCols(m);
    const CM PhiF = 2.0 * (v.F * v.Wff + Bm * v.Wfb.leftCols(m).adjoint());
    const CM PhiB = 2.0 * (Bm * v.Wff.topLeftCorner(m, m) + v.F * v.Wfb.leftCols(m));
    const CM LambdaF = v.F * WaConjT + Bm * WfbaConjT;
    const CM LambdaB = Bm * WaConjT.topRows(m) + v.F * Wfbb;
    // d W_ff / d tau = e_j conj(e_l); d W_fb / d tau = e_j + conj(lambda_l) W_fb(j, l).
    const CV Fe = v.F * v.e, Be = Bm * v.e.head(m), B1 = Bm.rowwise().sum();
    const CM Psi = Fe * Fe.adjoint() + Be * Be.adjoint() +
                   2.0 * (Fe * B1.adjoint() +
                          v.F * v.Wfb.leftCols(m) * lambda.head(m).conjugate().asDiagonal() * Bm.adjoint());
    const CV pbe = v.pb.cwiseProduct(v.e);
    const auto MIm = r.MI.leftCols(m);
    for (std::size_t k = 0; k < K; ++k) {
      const Eigen::MatrixXd& Gbar = seeds[k];
      CV& qb = qbar[k];
      const CM Fbar = Gbar * PhiF, Bbar = Gbar * PhiB;
      ModalGramianGradient& g = out[k];
      g.lambda.head(m) += 2.0 * (ColumnDots(v.F, Gbar * LambdaF, m) + ColumnDots(Bm, Gbar * LambdaB, m));
      double taubar = (Gbar.cast<cd>().cwiseProduct(Psi)).sum().real();
      // q_b = e o c + MI pb.
      CV cbar = v.e.conjugate().cwiseProduct(qb) + ColumnDots(r.OxV, Fbar, n);
      CV ebar = v.c.conjugate().cwiseProduct(qb);
      MIbar[k] += qb * v.pb.head(m).adjoint();
      CV pbbar = MIm.adjoint() * qb + ColumnDots(Y, Bbar, m);
      g.OxV += Fbar * v.c.conjugate().asDiagonal();
      Ybar[k] += Bbar * v.pb.head(m).conjugate().asDiagonal();
      // c = q_a - MI (pb o e).
      const CV w = -(MIm.adjoint() * cbar);
      MIbar[k] -= cbar * pbe.head(m).adjoint();
      pbbar += v.e.head(m).conjugate().cwiseProduct(w);
      ebar.head(m) += v.pb.head(m).conjugate().cwiseProduct(w);
      // e = e^{lambda tau}.
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j < m) g.lambda[j] += std::conj(tau * v.e[j]) * ebar[j];
        taubar += (std::conj(ebar[j]) * lambda[j] * v.e[j]).real();
      }
      // pb = sum over the previewed hits ahead of e^{lambda s_i} o beta_i, s_i = T_i - t_b.
      double tbbar = taubar;
      for (std::size_t i = v.end; i < hits; ++i) {
        if (!r.previewed[i]) continue;
        const double si = r.time[i] - v.t_b;
        double sbar = 0.0;
        for (Eigen::Index j = 0; j < m; ++j) {
          const cd ahead = std::exp(lambda[j] * si);
          betabar[k][i][j] += std::conj(ahead) * pbbar[j];
          const cd ab = ahead * r.beta[i][j];
          g.lambda[j] += std::conj(si * ab) * pbbar[j];
          sbar += (std::conj(pbbar[j]) * lambda[j] * ab).real();
        }
        timebar[k][i] += sbar;
        tbbar -= sbar;
      }
      timebar[k][v.end] += tbbar;
      if (iv > 0) timebar[k][r.intervals[iv - 1].end] -= taubar;
      qb = cbar;
    }
  }
  const CM MIm = r.MI.leftCols(m);
  for (std::size_t k = 0; k < K; ++k) {
    for (std::size_t i = 0; i < std::min(r.jumps_at_start, hits); ++i) jumpbar[k][i] += qbar[k];
    ModalGramianGradient& g = out[k];
    // Y = OxV MI + OrU.
    g.OxV += Ybar[k] * MIm.adjoint();
    MIbar[k] += r.OxV.adjoint() * Ybar[k];
    g.OrU.leftCols(m) = Ybar[k];
    // MI = M o IS with IS_km = 1 / (lambda_k + lambda_m), d IS = -IS^2 (d lambda_k + d lambda_m).
    for (Eigen::Index c = 0; c < m; ++c) {
      for (Eigen::Index j = 0; j < n; ++j) {
        const cd is = 1.0 / (lambda[j] + lambda[c]);
        g.M(j, c) = MIbar[k](j, c) * std::conj(is);
        const cd t = -MIbar[k](j, c) * std::conj(r.MI(j, c) * is);
        if (j < m) g.lambda[j] += t;
        g.lambda[c] += t;
      }
    }
    for (std::size_t i = 0; i < hits; ++i) {
      g.beta[r.order[i]] = betabar[k][i];
      g.jump[r.order[i]] = jumpbar[k][i];
      g.time[r.order[i]] = timebar[k][i];
    }
  }
  return out;
}

ClosedLoopGradient ClosedLoopGradientOf(const PreviewClosedLoop& loop,
                                        const ModalDecomposition& modes,
                                        const std::vector<RoadStepHit>& hits,
                                        const ClosedLoopModalGradient& g) {
  using CM = Eigen::MatrixXcd;
  const CM& V = modes.V;
  const CM& U = modes.U;
  const Eigen::MatrixXcd Nc = loop.N.cast<cd>();
  CM Vbar = g.V, Ubar = g.U;
  ClosedLoopGradient out;
  out.S = Eigen::MatrixXd::Zero(loop.S.rows(), loop.S.cols());
  out.time = g.time;
  out.Ox = g.Ox;
  out.Or = g.Or;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    const Eigen::VectorXd& d = hits[i].jump;
    // u_i = U d_i.
    if (g.jump[i].size()) Ubar += g.jump[i] * d.transpose();
    // beta_i = V' (S d_i).
    if (hits[i].previewed && g.beta[i].size()) {
      const Eigen::VectorXd w = loop.S * d;
      Vbar += w * g.beta[i].transpose();
      out.S += (V * g.beta[i].conjugate()).real() * d.transpose();
    }
  }
  // M = U N U'.
  const CM UcN = U.conjugate() * Nc;
  Ubar += g.M * UcN + g.M.transpose() * UcN;
  out.N = (U.adjoint() * g.M * U.conjugate()).real();
  out.Ac = ModesAdjoint(modes, g.lambda, Vbar, Ubar);
  return out;
}

double Contract(const ClosedLoopGradient& g, const ClosedLoopTangent& d,
                const Eigen::Ref<const Eigen::MatrixXd>& dOx,
                const Eigen::Ref<const Eigen::MatrixXd>& dOr) {
  double J = g.Ac.cwiseProduct(d.dAc).sum() + g.N.cwiseProduct(d.dN).sum() +
             g.S.cwiseProduct(d.dS).sum() + g.Ox.cwiseProduct(dOx).sum() +
             g.Or.cwiseProduct(dOr).sum();
  for (std::size_t i = 0; i < g.time.size(); ++i) J += g.time[i] * d.dtime[i];
  return J;
}

SpectralGramianAdjoint::SpectralGramianAdjoint(const PreviewClosedLoop& loop,
                                               const ModalDecomposition& modes,
                                               const std::vector<RoadStepHit>& hits,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Or)
    : loop_(loop), modes_(modes), hits_(hits), Ox_(Ox), Or_(Or) {
  value_ = internal::RecordedProjectedSpectralGramian(loop, hits, modes, Ox, Or, &record_);
}

std::vector<ClosedLoopGradient> SpectralGramianAdjoint::Gradients(
    const std::vector<Eigen::MatrixXd>& seeds) const {
  const Eigen::Index n = modes_.lambda.size();
  const std::vector<ModalGramianGradient> modal = ProjectedGramianAdjoint(record_, seeds, n);
  std::vector<ClosedLoopGradient> out;
  out.reserve(modal.size());
  for (const ModalGramianGradient& m : modal) {
    ClosedLoopModalGradient g;
    g.lambda = m.lambda;
    // OxV = Ox V, OrU = Or U'.
    g.V = Ox_.transpose() * m.OxV;
    g.U = m.OrU.transpose() * Or_;
    g.M = m.M;
    g.beta = m.beta;
    g.jump = m.jump;
    g.time = m.time;
    g.Ox = (m.OxV * modes_.V.adjoint()).real();
    g.Or = (m.OrU * modes_.U.conjugate()).real();
    out.push_back(ClosedLoopGradientOf(loop_, modes_, hits_, g));
  }
  return out;
}

Eigen::MatrixXd OutputGramian(const StepResponseGramians& g,
                              const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                              const Eigen::Ref<const Eigen::MatrixXd>& Or) {
  const Eigen::MatrixXd cross = Ox * g.Pxr * Or.transpose();
  const Eigen::MatrixXd W = Ox * g.Pxx * Ox.transpose() + cross + cross.transpose() +
                            Or * g.Prr * Or.transpose();
  return 0.5 * (W + W.transpose());
}

Eigen::MatrixXd OutputGramianTangent(const StepResponseGramians& g,
                                     const StepResponseGramians& dg,
                                     const Eigen::Ref<const Eigen::MatrixXd>& Ox,
                                     const Eigen::Ref<const Eigen::MatrixXd>& Or,
                                     const Eigen::Ref<const Eigen::MatrixXd>& dOx,
                                     const Eigen::Ref<const Eigen::MatrixXd>& dOr) {
  // d(Ox Pxx Ox') = dOx Pxx Ox' + (.)' + Ox dPxx Ox', and so on for each term.
  const Eigen::MatrixXd a = dOx * g.Pxx * Ox.transpose();
  const Eigen::MatrixXd b = dOx * g.Pxr * Or.transpose() + Ox * dg.Pxr * Or.transpose() +
                            Ox * g.Pxr * dOr.transpose();
  const Eigen::MatrixXd c = dOr * g.Prr * Or.transpose();
  const Eigen::MatrixXd W = a + a.transpose() + Ox * dg.Pxx * Ox.transpose() + b + b.transpose() +
                            c + c.transpose() + Or * dg.Prr * Or.transpose();
  return 0.5 * (W + W.transpose());
}

}  // namespace halfcar
