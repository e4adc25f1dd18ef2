#include "numerics/modal_decomposition.h"

#include <complex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "io/errors.h"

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
  const CMat V = eig.eigenvectors();
  Eigen::PartialPivLU<CMat> lu(V);
  // Reciprocal condition estimate of V: a defective (or nearly defective) matrix has no
  // usable eigenvector basis.
  const double rcond = lu.rcond();
  if (!(rcond > 1e-12)) {
    std::ostringstream s;
    s << "eigenvector basis numerically singular (reciprocal condition " << rcond
      << "): the matrix is defective or nearly so";
    throw SolverError(s.str());
  }
  ModalDecomposition m;
  m.lambda = eig.eigenvalues();
  m.V = V;
  m.U = lu.inverse();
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
  CMat Y = V.transpose() * CV;
  for (Eigen::Index l = 0; l < n; ++l) {
    for (Eigen::Index k = 0; k < n; ++k) Y(k, l) /= -(modes.lambda[k] + modes.lambda[l]);
  }
  const RMat X = (U.transpose() * Y * U).real();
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
