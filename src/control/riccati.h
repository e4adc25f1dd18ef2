#pragma once
// Continuous algebraic Riccati equation, MATLAB's care(A, B, Q, R):
//   A' S + S A - S B R^-1 B' S + Q = 0,
// S the stabilizing solution (A - B R^-1 B' S Hurwitz).
//
// Cold solves use Laub's Schur vector method on the Hamiltonian (SLICOT SB02MD, with
// scaling), polished by Newton–Kleinman steps. Warm solves (a nearby S is known, as in the
// statistical-linearization loop) run Newton–Kleinman from it: each step is one Lyapunov
// solve (SB03MD) and convergence is quadratic, so one or two steps reach round-off. A warm
// start that is not stabilizing, or does not converge, falls back to the Schur method.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "numerics/modal_decomposition.h"

namespace halfcar {

struct CareOptions {
  // Target relative residual; Newton steps run until it is met (or stagnate).
  double residual_tolerance = 1e-13;
  // Newton–Kleinman steps after which a warm start gives up and falls back to Schur.
  int max_newton_steps = 8;
  // Closed-loop poles cost an extra eigenvalue solve; callers that decompose the closed loop
  // anyway (the response computation) switch this off and check stability themselves.
  bool compute_closed_loop_poles = true;
  // CareByChord steps before it gives up (the caller then falls back to Newton–Kleinman).
  int max_chord_steps = 12;

  // residual_tolerance in (0, 1e-8], max_newton_steps in [0, 100], max_chord_steps in
  // [0, 1000]; on failure *why names the field. Every Care* function throws
  // std::invalid_argument for options that are not valid.
  bool IsValid(std::string* why) const;
};

// The route that produced a CareSolution.
enum class CareMethod {
  kSchur,          // SB02MD (cold, or a warm start's last fallback), then Newton polish
  kNewtonKleinman, // warm Newton–Kleinman with SB03MD Lyapunov solves
  kChord,          // CareByChord from a warm start
  kEigenvectors,   // CareByEigenvectors (cold)
};
const char* ToString(CareMethod method);

struct CareSolution {
  Eigen::MatrixXd S;                  // n x n, symmetric positive semidefinite
  Eigen::VectorXcd closed_loop_poles; // eigenvalues of A - B R^-1 B' S (if computed)
  double relative_residual = 0;       // see CareRelativeResidual
  int newton_steps = 0;               // Newton–Kleinman steps taken
  int chord_steps = 0;                // CareByChord steps taken
  CareMethod method = CareMethod::kSchur;
  // A modal decomposition (with its real form) of a closed loop a few polish steps from
  // A - N S, when the route made one: the eigenvector method's stable subspace, the chord's
  // last refreshed basis. Empty (no rows) otherwise. RefineDiagonalization carries it to the
  // final closed loop for the cost of three products.
  ModalDecomposition closed_loop_basis;
  bool used_schur() const { return method == CareMethod::kSchur; }
};

// A: n x n; B: n x m; Q: n x n symmetric >= 0; R: m x m symmetric > 0; (A, B) stabilizable
// and no unobservable mode of (Q, A) on the imaginary axis. Throws SolverError when no
// stabilizing solution exists or the achieved residual is above 1e-8.
CareSolution CareBySchur(const Eigen::Ref<const Eigen::MatrixXd>& A,
                  const Eigen::Ref<const Eigen::MatrixXd>& B,
                  const Eigen::Ref<const Eigen::MatrixXd>& Q,
                  const Eigen::Ref<const Eigen::MatrixXd>& R, const CareOptions& options = {});

// The same equation as CareBySchur, by Newton–Kleinman from S0 (n x n, stabilizing).
CareSolution CareByNewtonKleinman(const Eigen::Ref<const Eigen::MatrixXd>& A,
                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                      const Eigen::Ref<const Eigen::MatrixXd>& R,
                      const Eigen::Ref<const Eigen::MatrixXd>& S0,
                      const CareOptions& options = {});

// As CareByNewtonKleinman, by the chord (simplified Newton) method: every step solves the Newton
// equation with the closed loop frozen at a nearby Ac0,
//   Ac0' X + X Ac0 = -(A'S + SA - S N S + Q),   S <- S + X,
// in the modal basis of Ac0 (a few complex products, no factorization). In the fixed point
// Ac0 is the previous iterate's closed loop, whose decomposition the response has already
// made. Convergence is linear at a rate ~ ||(A - N S) - Ac0|| / sep(Ac0); when a step
// contracts less than tenfold the current closed loop is decomposed afresh (a Newton step).
// Returns nullopt when the residual grows, `max_chord_steps` pass, a closed loop is not
// stable or not diagonalizable: the caller falls back to CareByNewtonKleinman. Closed-loop poles are
// computed only if options.compute_closed_loop_poles.
std::optional<CareSolution> CareByChord(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                      const Eigen::Ref<const Eigen::MatrixXd>& R,
                                      const Eigen::Ref<const Eigen::MatrixXd>& S0,
                                      const ModalDecomposition& near_closed_loop,
                                      const CareOptions& options = {});

// Cold solve by the eigenvector method (MacFarlane, Potter): the stable eigenvectors
// [X1; X2] of the Hamiltonian [A, -N; -Q, -A'] give S = X2 X1^-1, and (lambda, X1) is the
// modal decomposition of A - N S, in which CareByChord then polishes S to the target residual.
// About twice as fast as the Schur method at n = 10, but not backward stable for clustered
// or defective spectra: returns nullopt when the stable/unstable split is unclear, X1 is
// ill-conditioned or the polish stalls, and the caller falls back to CareBySchur.
std::optional<CareSolution> CareByEigenvectors(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                               const Eigen::Ref<const Eigen::MatrixXd>& B,
                                               const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                               const Eigen::Ref<const Eigen::MatrixXd>& R,
                                               const CareOptions& options = {});

// ||A'S + SA - S N S + Q||_F / (||A'S||_F + ||SA||_F + ||S N S||_F + ||Q||_F), N = B R^-1 B'.
double CareRelativeResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& N,
                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            const Eigen::Ref<const Eigen::MatrixXd>& S);

// The change dS of the stabilizing solution S along a change (dA, dN, dQ) of the data
// (N = B R^-1 B'): differentiating the CARE gives the Lyapunov equation
//   Ac' dS + dS Ac + dA' S + S dA - S dN S + dQ = 0,   Ac = A - N S,
// solved in the modal basis of Ac (`closed_loop`, which the fixed point already has): one
// ModalLyap, a few small products.
Eigen::MatrixXd CareSensitivity(const ModalDecomposition& closed_loop,
                                const Eigen::Ref<const Eigen::MatrixXd>& S,
                                const Eigen::Ref<const Eigen::MatrixXd>& dA,
                                const Eigen::Ref<const Eigen::MatrixXd>& dN,
                                const Eigen::Ref<const Eigen::MatrixXd>& dQ);

// MATLAB's [K, S, E] = lqr(A, B, Q, R): u = -K x minimizes integral x'Qx + u'Ru.
struct LqrSolution {
  Eigen::MatrixXd K;   // m x n, R^-1 B' S
  Eigen::MatrixXd S;   // n x n
  Eigen::VectorXcd E;  // closed-loop poles
};
LqrSolution Lqr(const Eigen::Ref<const Eigen::MatrixXd>& A,
                const Eigen::Ref<const Eigen::MatrixXd>& B,
                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                const Eigen::Ref<const Eigen::MatrixXd>& R);

}  // namespace halfcar
