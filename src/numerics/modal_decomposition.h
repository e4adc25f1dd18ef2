#pragma once
// Eigen-decomposition A = V diag(lambda) V^-1 of a real diagonalizable matrix, and the
// Lyapunov solve it reduces to two products: with Y = V' C V and U = V^-1,
//   A' X + X A + C = 0   <=>   X = U' [ -Y_kl / (lambda_k + lambda_l) ] U.
// The closed loops of the half car have distinct, stable modes; the spectral response works
// in the same basis, so one decomposition per closed loop serves the response and the next
// Riccati refinement (control/riccati.h, CareChord).
#include <Eigen/Core>

namespace halfcar {

struct ModalDecomposition {
  Eigen::VectorXcd lambda;  // eigenvalues (conjugate pairs for complex modes)
  Eigen::MatrixXcd V;       // right eigenvectors, one per column
  Eigen::MatrixXcd U;       // V^-1: rows are the left eigenvectors
  // -1 / (lambda_k + lambda_l), the modal Lyapunov weights (ModalLyap); filled by
  // Diagonalize, or left empty and then computed on each ModalLyap call.
  Eigen::MatrixXcd lyap_weights;
};

// Throws SolverError when the eigenvalue iteration fails or the eigenvector matrix is
// numerically singular (A defective or nearly so).
ModalDecomposition Diagonalize(const Eigen::Ref<const Eigen::MatrixXd>& A);

// X solving A' X + X A + C = 0 for the A that `modes` decomposes; C symmetric. Requires
// lambda_k + lambda_l != 0 for all k, l (true for A Hurwitz). X is the real part of the modal
// back-transform; its error grows with the condition number of V.
Eigen::MatrixXd ModalLyap(const ModalDecomposition& modes,
                          const Eigen::Ref<const Eigen::MatrixXd>& C);

}  // namespace halfcar
