#include "numerics/modal_decomposition.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "base/errors.h"
#include "numerics/complex_product.h"

namespace halfcar {

namespace {

using cd = std::complex<double>;

// The decomposition from a real basis T with A T = T D, D block diagonal as in the header
// (the columns of a pair a +- ib hold the real and imaginary parts of its eigenvector, lambda
// listing a + ib first): v = x + iy, and the rows of T^-1 give the left eigenvectors,
// u = (r_x - i r_y) / 2 with conj(u) for the conjugate. One real LU instead of a complex one.
// Columns are normalized here.
template <int N>
ModalDecomposition FromRealBasis(Eigen::Matrix<double, N, N> T, const Eigen::VectorXcd& lambda) {
  using RMat = Eigen::Matrix<double, N, N>;
  using CMat = Eigen::Matrix<cd, N, N>;
  const Eigen::Index n = T.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    const bool pair = lambda[k].imag() != 0.0 && k + 1 < n;
    const double norm = pair ? std::hypot(T.col(k).norm(), T.col(k + 1).norm()) : T.col(k).norm();
    if (!(norm > 0.0)) throw SolverError("eigen-decomposition returned a zero eigenvector");
    T.col(k) /= norm;
    if (pair) T.col(++k) /= norm;
  }
  const RMat T_inv = Eigen::PartialPivLU<RMat>(T).inverse();
  CMat V(n, n), U(n, n);
  RMat D = RMat::Zero(n, n);
  std::vector<int> starts;
  for (Eigen::Index k = 0; k < n; ++k) {
    starts.push_back(static_cast<int>(k));
    if (lambda[k].imag() != 0.0 && k + 1 < n) {
      V.col(k).real() = T.col(k);
      V.col(k).imag() = T.col(k + 1);
      V.col(k + 1) = V.col(k).conjugate();
      U.row(k).real() = 0.5 * T_inv.row(k);
      U.row(k).imag() = -0.5 * T_inv.row(k + 1);
      U.row(k + 1) = U.row(k).conjugate();
      D(k, k) = D(k + 1, k + 1) = lambda[k].real();
      D(k, k + 1) = lambda[k].imag();
      D(k + 1, k) = -lambda[k].imag();
      ++k;
    } else {
      V.col(k) = T.col(k).template cast<cd>();
      U.row(k) = T_inv.row(k).template cast<cd>();
      D(k, k) = lambda[k].real();
    }
  }
  // Reciprocal condition number of V in the 1-norm (computed with |re| + |im| for the
  // modulus, within a factor 2): a defective or nearly defective matrix has no usable
  // eigenvector basis.
  auto norm1 = [](const CMat& M) {
    return (M.real().cwiseAbs() + M.imag().cwiseAbs()).colwise().sum().maxCoeff();
  };
  const double rcond = 1.0 / (norm1(V) * norm1(U));
  if (!(rcond > 1e-12)) {
    std::ostringstream s;
    s << "eigenvector basis numerically singular (reciprocal condition " << rcond
      << "): the matrix is defective or nearly so";
    throw SolverError(s.str());
  }
  ModalDecomposition m;
  m.lambda = lambda;
  m.V = V;
  m.U = U;
  m.T = T;
  m.T_inv = T_inv;
  m.D = D;
  m.block_start = Eigen::Map<const Eigen::VectorXi>(starts.data(), starts.size());
  return m;
}

// Fixed-size storage for the half car (n = 10) keeps the small products unrolled and
// allocation-free; other sizes run the same code on dynamic matrices.
template <int N>
ModalDecomposition DiagonalizeImpl(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  using RMat = Eigen::Matrix<double, N, N>;
  Eigen::EigenSolver<RMat> eig(RMat(A), true);
  if (eig.info() != Eigen::Success) {
    throw SolverError("eigen-decomposition failed to converge");
  }
  // Eigen's real "pseudo-eigenvectors" are the real basis T of FromRealBasis.
  return FromRealBasis<N>(eig.pseudoEigenvectors(), eig.eigenvalues());
}

// The basis being refined: fixed-size, and without the complex form, which only the last step
// builds (FromRealBasis); the block structure is that of the decomposition refined.
template <int N>
struct RealBasis {
  Eigen::Matrix<double, N, N> T, T_inv;
  Eigen::Matrix<cd, N, 1> lambda;
};

// First-order perturbation of the eigenpairs of `near` to A. In the real basis of `near`,
// F = T^-1 A T is D plus a small part; with c_k the coordinates of mode k's eigenvector in
// that basis (e_p + i e_p+1 for a pair's first mode, e_p for a real one) and d_k' those of its
// left eigenvector (d_k' c_j = delta_kj),
//   lambda_k <- d_k' F c_k,   c_k <- c_k + sum_{j != k} c_j (d_j' F c_k) / (lambda_k - lambda_j),
// exact up to O(max coefficient^2). Two real products and one more for the new T.
// `worst` returns the largest coefficient; false (and `next` unset) when it is above
// `max_correction`.
template <int N>
bool RefinementStep(const RealBasis<N>& near, const Eigen::VectorXi& block_start,
                    const Eigen::Ref<const Eigen::MatrixXd>& A, double max_correction,
                    double& worst, RealBasis<N>& next) {
  using RMat = Eigen::Matrix<double, N, N>;
  using CVec = Eigen::Matrix<cd, N, 1>;
  const Eigen::Index n = A.rows();
  const RMat& T = near.T;
  const RMat Ar = A;
  const RMat AT = Ar.lazyProduct(T);
  const RMat F = near.T_inv.lazyProduct(AT);
  const CVec& lambda = near.lambda;
  const Eigen::Index blocks = block_start.size();
  auto block_size = [&](Eigen::Index b) {
    return (b + 1 < blocks ? block_start[b + 1] : n) - block_start[b];
  };
  CVec refined(n);
  RMat W(n, n);  // T' = T (I + W)
  worst = 0.0;
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index p = block_start[b];
    const bool pair = block_size(b) == 2;
    // g = F c_k for the block's first mode.
    CVec g(n);
    g.real() = F.col(p);
    if (pair) {
      g.imag() = F.col(p + 1);
    } else {
      g.imag().setZero();
    }
    const cd lk = lambda[p];
    refined[p] = pair ? 0.5 * cd(g[p].real() + g[p + 1].imag(), g[p].imag() - g[p + 1].real())
                      : cd(g[p].real(), 0.0);
    if (pair) refined[p + 1] = std::conj(refined[p]);
    CVec w = CVec::Zero(n);
    for (Eigen::Index c = 0; c < blocks; ++c) {
      const Eigen::Index q = block_start[c];
      if (block_size(c) == 2) {
        // Modes q (c = e_q + i e_q+1, d = (e_q - i e_q+1) / 2) and its conjugate.
        const cd half_plus = 0.5 * cd(g[q].real() + g[q + 1].imag(), g[q].imag() - g[q + 1].real());
        const cd half_minus = 0.5 * cd(g[q].real() - g[q + 1].imag(), g[q].imag() + g[q + 1].real());
        // Coefficients of c_q (none for mode k itself) and of conj(c_q) (never mode k).
        const cd a = q != p ? half_plus / (lk - lambda[q]) : cd(0.0);
        const cd z = half_minus / (lk - std::conj(lambda[q]));
        worst = std::max(worst, std::max(std::norm(a), std::norm(z)));
        w[q] += a + z;
        w[q + 1] += cd(0.0, 1.0) * (a - z);
      } else if (q != p) {
        const cd a = g[q] / (lk - lambda[q]);
        worst = std::max(worst, std::norm(a));
        w[q] += a;
      }
    }
    W.col(p) = w.real();
    if (pair) W.col(p + 1) = w.imag();
  }
  worst = std::sqrt(worst);  // tracked squared above (std::abs would cost a hypot each)
  if (!(worst <= max_correction)) return false;
  next.T = T;
  next.T.noalias() += T.lazyProduct(W);
  next.lambda = refined;
  return true;
}

// Steps until one whose coefficients are at most kConverged (its own error is then of order
// kConverged^2, below round-off); each step squares them, so one or two steps from a basis
// within 1e-4. A step that does not cut them tenfold means A is not close enough. Only the
// last step's basis is normalized and put in complex form.
template <int N>
std::optional<ModalDecomposition> RefineImpl(const ModalDecomposition& near,
                                             const Eigen::Ref<const Eigen::MatrixXd>& A,
                                             double max_correction, int max_steps) {
  using RMat = Eigen::Matrix<double, N, N>;
  constexpr double kConverged = 1e-8;
  RealBasis<N> current{near.T, near.T_inv, near.lambda}, next;
  double bound = max_correction;
  for (int step = 0; step < max_steps; ++step) {
    double worst = 0.0;
    if (!RefinementStep<N>(current, near.block_start, A, bound, worst, next)) return std::nullopt;
    if (worst <= kConverged) {
      try {
        return FromRealBasis<N>(next.T, Eigen::VectorXcd(next.lambda));
      } catch (const SolverError&) {
        return std::nullopt;
      }
    }
    // No conditioning test here: an ill-conditioned basis shows as corrections that do not
    // shrink tenfold, and the last step's FromRealBasis checks the final one.
    current.T = next.T;
    current.T_inv = Eigen::PartialPivLU<RMat>(current.T).inverse();
    if (!current.T_inv.allFinite()) return std::nullopt;
    current.lambda = next.lambda;
    bound = 0.1 * worst;
  }
  return std::nullopt;
}

// D_i' Y + Y D_j = -C for one block pair, D_i = [a_i b_i; -b_i a_i] (or a 1 x 1 block a_i
// with b_i = 0), in closed form. A 2-vector (y1, y2) is the complex number y1 + i y2, on
// which D' acts from the left and D from the right as multiplication by a + ib; a real
// 2 x 2 Y splits into a part commuting with J = [0 1; -1 0] (p + iq ~ [p q; -q p]) and an
// anticommuting part (r + it ~ [r t; t -r]), each solved by one complex division.
template <typename Mat>
void SolveBlockSylvester(const Mat& Ct, Eigen::Index ci, Eigen::Index p, double ai, double bi,
                         Eigen::Index cj, Eigen::Index q, double aj, double bj, Mat& Y) {
  const double s = ai + aj;
  if (p == 1 && q == 1) {
    Y(ci, cj) = -Ct(ci, cj) / s;
  } else if (p == 2 && q == 1) {
    const cd z = -cd(Ct(ci, cj), Ct(ci + 1, cj)) / cd(s, bi);
    Y(ci, cj) = z.real();
    Y(ci + 1, cj) = z.imag();
  } else if (p == 1 && q == 2) {
    const cd w = -cd(Ct(ci, cj), Ct(ci, cj + 1)) / cd(s, bj);
    Y(ci, cj) = w.real();
    Y(ci, cj + 1) = w.imag();
  } else {
    const double c11 = Ct(ci, cj), c12 = Ct(ci, cj + 1), c21 = Ct(ci + 1, cj),
                 c22 = Ct(ci + 1, cj + 1);
    const cd plus = -cd(0.5 * (c11 + c22), 0.5 * (c12 - c21)) / cd(s, bj - bi);
    const cd minus = -cd(0.5 * (c11 - c22), 0.5 * (c12 + c21)) / cd(s, bi + bj);
    Y(ci, cj) = plus.real() + minus.real();
    Y(ci, cj + 1) = plus.imag() + minus.imag();
    Y(ci + 1, cj) = minus.imag() - plus.imag();
    Y(ci + 1, cj + 1) = plus.real() - minus.real();
  }
}

template <int N>
Eigen::MatrixXd ModalLyapReal(const ModalDecomposition& modes,
                              const Eigen::Ref<const Eigen::MatrixXd>& C) {
  using RMat = Eigen::Matrix<double, N, N>;
  const Eigen::Index n = C.rows();
  // Fixed-size views of the dynamic storage (no copies).
  const Eigen::Map<const RMat> T(modes.T.data(), n, n), T_inv(modes.T_inv.data(), n, n),
      D(modes.D.data(), n, n);
  const RMat Cr = C;
  const RMat CT = Cr.lazyProduct(T);
  const RMat Ct = T.transpose().lazyProduct(CT);
  RMat Y(n, n);
  const Eigen::Index blocks = modes.block_start.size();
  for (Eigen::Index j = 0; j < blocks; ++j) {
    const Eigen::Index cj = modes.block_start[j];
    const Eigen::Index q = (j + 1 < blocks ? modes.block_start[j + 1] : n) - cj;
    const double aj = D(cj, cj), bj = q == 2 ? D(cj, cj + 1) : 0.0;
    for (Eigen::Index i = 0; i <= j; ++i) {
      const Eigen::Index ci = modes.block_start[i];
      const Eigen::Index p = (i + 1 < blocks ? modes.block_start[i + 1] : n) - ci;
      const double ai = D(ci, ci), bi = p == 2 ? D(ci, ci + 1) : 0.0;
      SolveBlockSylvester(Ct, ci, p, ai, bi, cj, q, aj, bj, Y);
      // Y is symmetric with C: the mirror block, unless this block is its own mirror (i == j),
      // which the solve has filled whole.
      if (i != j) Y.block(cj, ci, q, p) = Y.block(ci, cj, p, q).transpose();
    }
  }
  const RMat YTi = Y.lazyProduct(T_inv);
  const RMat X = T_inv.transpose().lazyProduct(YTi);
  return 0.5 * (X + X.transpose());
}

template <int N>
Eigen::MatrixXd ModalLyapImpl(const ModalDecomposition& modes,
                              const Eigen::Ref<const Eigen::MatrixXd>& C) {
  if (modes.T.rows() == C.rows() && modes.block_start.size() > 0) {
    return ModalLyapReal<N>(modes, C);
  }
  using RMat = Eigen::Matrix<double, N, N>;
  using CMat = Eigen::Matrix<cd, N, N>;
  const Eigen::Index n = C.rows();
  const CMat V = modes.V, U = modes.U;
  const RMat Cr = C;
  // C V from two real products (C is real).
  const RMat Vr = V.real(), Vi = V.imag();
  CMat CV(n, n);
  CV.real() = Cr * Vr;
  CV.imag() = Cr * Vi;
  CMat Y = ComplexProduct<N>(V.transpose(), CV);
  for (Eigen::Index l = 0; l < n; ++l) {
    for (Eigen::Index k = 0; k < n; ++k) Y(k, l) /= -(modes.lambda[k] + modes.lambda[l]);
  }
  const RMat X = ComplexProduct<N>(U.transpose(), ComplexProduct<N>(Y, U)).real();
  return 0.5 * (X + X.transpose());
}

}  // namespace

ModalDecomposition Diagonalize(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("Diagonalize: matrix not square");
  if (!A.allFinite()) throw SolverError("eigen-decomposition of a matrix with NaN or Inf");
  return A.rows() == 10 ? DiagonalizeImpl<10>(A) : DiagonalizeImpl<Eigen::Dynamic>(A);
}

std::optional<ModalDecomposition> RefineDiagonalization(const ModalDecomposition& near,
                                                        const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                        double max_correction, int max_steps) {
  if (A.rows() != A.cols() || near.T.rows() != A.rows() || near.block_start.size() == 0) {
    throw std::invalid_argument(
        "RefineDiagonalization: A does not match the decomposition's size or real form");
  }
  if (!A.allFinite()) return std::nullopt;
  return A.rows() == 10 ? RefineImpl<10>(near, A, max_correction, max_steps)
                        : RefineImpl<Eigen::Dynamic>(near, A, max_correction, max_steps);
}

Eigen::VectorXi ConjugateModes(const ModalDecomposition& modes) {
  const Eigen::Index n = modes.lambda.size(), blocks = modes.block_start.size();
  Eigen::VectorXi conjugate(n);
  for (Eigen::Index k = 0; k < n; ++k) conjugate[k] = static_cast<int>(k);
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const int p = modes.block_start[b];
    if ((b + 1 < blocks ? modes.block_start[b + 1] : n) - p == 2) {
      conjugate[p] = p + 1;
      conjugate[p + 1] = p;
    }
  }
  return conjugate;
}

ModalDecomposition ModalDecompositionFromRealBasis(const Eigen::Ref<const Eigen::MatrixXd>& T,
                                                   const Eigen::VectorXcd& lambda) {
  if (T.rows() != T.cols() || lambda.size() != T.rows()) {
    throw std::invalid_argument("ModalDecompositionFromRealBasis: sizes do not match");
  }
  return T.rows() == 10 ? FromRealBasis<10>(T, lambda) : FromRealBasis<Eigen::Dynamic>(T, lambda);
}

Eigen::MatrixXd ModalLyap(const ModalDecomposition& modes,
                          const Eigen::Ref<const Eigen::MatrixXd>& C) {
  if (C.rows() != modes.V.rows() || C.cols() != modes.V.rows()) {
    throw std::invalid_argument("ModalLyap: C does not match the decomposition's size");
  }
  return C.rows() == 10 ? ModalLyapImpl<10>(modes, C) : ModalLyapImpl<Eigen::Dynamic>(modes, C);
}

}  // namespace halfcar
