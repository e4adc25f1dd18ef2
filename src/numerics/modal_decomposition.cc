#include "numerics/modal_decomposition.h"

#include <cmath>
#include <complex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "io/errors.h"
#include "numerics/complex_product.h"

namespace halfcar {

namespace {

using cd = std::complex<double>;

// Fixed-size storage for the half car (n = 10) keeps the small products unrolled and
// allocation-free; other sizes run the same code on dynamic matrices.
template <int N>
ModalDecomposition DiagonalizeImpl(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  using RMat = Eigen::Matrix<double, N, N>;
  using CMat = Eigen::Matrix<cd, N, N>;
  Eigen::EigenSolver<RMat> eig(RMat(A), true);
  if (eig.info() != Eigen::Success) {
    throw SolverError("eigen-decomposition failed to converge");
  }
  // Eigen's real "pseudo-eigenvectors" T give A T = T D with D block diagonal (a 2 x 2
  // block [a b; -b a] per pair a +- ib, stored in adjacent columns x, y of T). Then
  // v = x + iy, and the rows of T^-1 give the left eigenvectors: u = (r_x - i r_y) / 2 with
  // conj(u) for the conjugate. One real LU instead of a complex one.
  const Eigen::Index n = A.rows();
  RMat T = eig.pseudoEigenvectors();
  const Eigen::VectorXcd& lambda = eig.eigenvalues();
  for (Eigen::Index k = 0; k < n; ++k) {
    const bool pair = lambda[k].imag() != 0.0 && k + 1 < n;
    const double norm = pair ? std::hypot(T.col(k).norm(), T.col(k + 1).norm()) : T.col(k).norm();
    if (!(norm > 0.0)) throw SolverError("eigen-decomposition returned a zero eigenvector");
    T.col(k) /= norm;
    if (pair) T.col(++k) /= norm;
  }
  const RMat T_inv = Eigen::PartialPivLU<RMat>(T).inverse();
  CMat V(n, n), U(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (lambda[k].imag() != 0.0 && k + 1 < n) {
      V.col(k).real() = T.col(k);
      V.col(k).imag() = T.col(k + 1);
      V.col(k + 1) = V.col(k).conjugate();
      U.row(k).real() = 0.5 * T_inv.row(k);
      U.row(k).imag() = -0.5 * T_inv.row(k + 1);
      U.row(k + 1) = U.row(k).conjugate();
      ++k;
    } else {
      V.col(k) = T.col(k).template cast<cd>();
      U.row(k) = T_inv.row(k).template cast<cd>();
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
  m.lyap_weights.resize(A.rows(), A.rows());
  for (Eigen::Index l = 0; l < A.rows(); ++l) {
    for (Eigen::Index k = 0; k < A.rows(); ++k) {
      m.lyap_weights(k, l) = -1.0 / (m.lambda[k] + m.lambda[l]);
    }
  }
  return m;
}

template <int N>
Eigen::MatrixXd ModalLyapImpl(const ModalDecomposition& modes,
                              const Eigen::Ref<const Eigen::MatrixXd>& C) {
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
  if (modes.lyap_weights.rows() == n) {
    Y.array() *= CMat(modes.lyap_weights).array();
  } else {
    for (Eigen::Index l = 0; l < n; ++l) {
      for (Eigen::Index k = 0; k < n; ++k) Y(k, l) /= -(modes.lambda[k] + modes.lambda[l]);
    }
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

Eigen::MatrixXd ModalLyap(const ModalDecomposition& modes,
                          const Eigen::Ref<const Eigen::MatrixXd>& C) {
  if (C.rows() != modes.V.rows() || C.cols() != modes.V.rows()) {
    throw std::invalid_argument("ModalLyap: C does not match the decomposition's size");
  }
  return C.rows() == 10 ? ModalLyapImpl<10>(modes, C) : ModalLyapImpl<Eigen::Dynamic>(modes, C);
}

}  // namespace halfcar
