#pragma once
// Eigen-decomposition A = V diag(lambda) V^-1 of a real diagonalizable matrix, and the
// Lyapunov solve it reduces to two products: with Y = V' C V and U = V^-1,
//   A' X + X A + C = 0   <=>   X = U' [ -Y_kl / (lambda_k + lambda_l) ] U.
// The closed loops of the half car have distinct, stable modes; the spectral response works
// in the same basis, so one decomposition per closed loop serves the response and the next
// Riccati refinement (control/riccati.h, CareByChord).
#include <optional>

#include <Eigen/Core>

namespace halfcar {

struct ModalDecomposition {
  Eigen::VectorXcd lambda;  // eigenvalues (conjugate pairs for complex modes)
  Eigen::MatrixXcd V;       // right eigenvectors, one per column
  Eigen::MatrixXcd U;       // V^-1: rows are the left eigenvectors
  // The same basis in real form (filled by Diagonalize; may be left empty): A T = T D with
  // D block diagonal, a 1 x 1 block per real mode and [a b; -b a] per pair a +- ib, whose
  // columns x, y in T are the real and imaginary parts of the pair's eigenvector.
  Eigen::MatrixXd T, T_inv;
  Eigen::VectorXi block_start;  // first column of each block of D (size 1 or 2)
  Eigen::MatrixXd D;
};

// The index of each mode's conjugate (itself for a real mode), from the real form: a pair's
// block lists lambda and then conj(lambda), with conjugate eigenvectors. Without the real
// form every mode is its own.
Eigen::VectorXi ConjugateModes(const ModalDecomposition& modes);

// Throws SolverError when the eigenvalue iteration fails or the eigenvector matrix is
// numerically singular (A defective or nearly so).
ModalDecomposition Diagonalize(const Eigen::Ref<const Eigen::MatrixXd>& A);

// The decomposition of A from a real basis T with A T = T D, D block diagonal as above: a
// real mode's column is its eigenvector, a pair's two columns the real and imaginary parts of
// the eigenvector of the eigenvalue with positive imaginary part, which lambda lists first
// (Eigen's pseudo-eigenvectors). Columns are normalized; throws SolverError as Diagonalize.
ModalDecomposition ModalDecompositionFromRealBasis(const Eigen::Ref<const Eigen::MatrixXd>& T,
                                                   const Eigen::VectorXcd& lambda);

// The decomposition of A from that of a nearby matrix (`near`, with its real form), by
// first-order perturbation steps of every eigenpair: three real products and an LU each,
// against the QR iteration of Diagonalize. A step's coefficients are
// |u_j (A - A_near) v_k| / |lambda_k - lambda_j| and its error their square: steps run until
// they are below 1e-8 (error below round-off). Returns nullopt when the first step's exceed
// `max_correction` (A too far from the matrix `near` decomposes, or eigenvalues too close),
// when a step does not cut them tenfold or `max_steps` pass, or the basis becomes singular.
std::optional<ModalDecomposition> RefineDiagonalization(const ModalDecomposition& near,
                                                        const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                        double max_correction = 1e-4,
                                                        int max_steps = 3);

// X solving A' X + X A + C = 0 (MATLAB's lyap(A', C); the Lyapunov convention of
// docs/architecture.md) for the A that `modes` decomposes; C symmetric. Requires
// lambda_k + lambda_l != 0 for all k, l (true for A Hurwitz). With the real form, Y = T'CT
// solves D'Y + Y D = -T'CT block pair by block pair (in closed form, one or two complex
// divisions each) and X = T^-T Y T^-1, four real products in all; otherwise the complex route of the header comment. The error grows
// with the condition number of the basis.
Eigen::MatrixXd ModalLyap(const ModalDecomposition& modes,
                          const Eigen::Ref<const Eigen::MatrixXd>& C);

}  // namespace halfcar
