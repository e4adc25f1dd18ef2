#include "response/step_response_tangent.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "numerics/complex_product.h"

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
        const Mat CM = Product(C[p], M);  // M is symmetric: M C' = (C M)'
        // N = B R^-1 B' changes only with the masses, the geometry and the control weights
        // (not with the Bouc-Wen coefficients of the fixed point's Jacobian): no product
        // for dN = 0.
        if (directions[p].dN.cwiseAbs().maxCoeff() > 0.0) {
          dM[p] = Product(ComplexRealProduct<N>(U, RMat(directions[p].dN)), Ut) - CM -
                  CM.transpose();
        } else {
          dM[p] = -CM - CM.transpose();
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
