#include "control/riccati.h"

#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "base/errors.h"
#include "base/number_rule.h"
#include "control/lyapunov.h"
#include "control/slicot.h"

namespace halfcar {

namespace {

using Eigen::MatrixXd;

void CheckShapes(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                 const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R,
                 const CareOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw std::invalid_argument("CareOptions: " + why);
  const auto n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m) {
    std::ostringstream s;
    s << "care: shapes A " << A.rows() << "x" << A.cols() << ", B " << B.rows() << "x"
      << B.cols() << ", Q " << Q.rows() << "x" << Q.cols() << ", R " << R.rows() << "x"
      << R.cols() << " do not fit (expected A n x n, B n x m, Q n x n, R m x m)";
    throw std::invalid_argument(s.str());
  }
}

// N = B R^-1 B' via the Cholesky factor of R (R > 0 required).
MatrixXd ControlWeightedGramian(const Eigen::Ref<const MatrixXd>& B,
                                const Eigen::Ref<const MatrixXd>& R) {
  Eigen::LLT<MatrixXd> llt(R);
  if (llt.info() != Eigen::Success) {
    throw SolverError("care: R is not symmetric positive definite");
  }
  const MatrixXd L_inv_Bt = llt.matrixL().solve(B.transpose());
  return L_inv_Bt.transpose() * L_inv_Bt;
}

// Schur vector method, SB02MD.
MatrixXd SolveBySchur(const Eigen::Ref<const MatrixXd>& A, const MatrixXd& N,
                      const Eigen::Ref<const MatrixXd>& Q) {
  const int n = static_cast<int>(A.rows());
  const int n2 = 2 * n;
  MatrixXd a = A, g = N, q = 0.5 * (Q + Q.transpose());
  MatrixXd s(n2, n2), u(n2, n2);
  std::vector<double> wr(n2), wi(n2);
  std::vector<int> iwork(n2), bwork(n2);
  const int ldwork = 6 * n + 16 + n2 * n2;
  std::vector<double> dwork(ldwork);
  double rcond = 0;
  int info = 0;
  slicot::sb02md("C", "D", "U", "G", "S", &n, a.data(), &n, g.data(), &n, q.data(), &n, &rcond,
                 wr.data(), wi.data(), s.data(), &n2, u.data(), &n2, iwork.data(), dwork.data(),
                 &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
  switch (info) {
    case 0:
      break;
    case 2:
      throw SolverError("care: the Hamiltonian could not be reduced to real Schur form");
    case 3:
      throw SolverError("care: reordering of the Hamiltonian's real Schur form failed");
    case 4:
      throw SolverError(
          "care: no stabilizing solution (the Hamiltonian has eigenvalues on or near the "
          "imaginary axis: (A, B) not stabilizable or (Q, A) has an undetectable mode there)",
          SolverFailure::kNoController);
    case 5:
      throw SolverError("care: no stabilizing solution (U11 singular to working precision)",
                        SolverFailure::kNoController);
    default:
      throw std::logic_error("care: SB02MD returned info " + std::to_string(info));
  }
  return 0.5 * (q + q.transpose());
}

struct NewtonOutcome {
  bool converged = false;
  int steps = 0;
};

// Newton–Kleinman: solve (A - N S_k)' S_{k+1} + S_{k+1} (A - N S_k) + Q + S_k N S_k = 0.
// Requires A - N S_0 Hurwitz, which each Lyapunov solve confirms via its Schur form.
NewtonOutcome NewtonKleinman(const Eigen::Ref<const MatrixXd>& A, const MatrixXd& N,
                             const Eigen::Ref<const MatrixXd>& Q, MatrixXd& S,
                             const CareOptions& options) {
  const int n = static_cast<int>(A.rows());
  NewtonOutcome out;
  internal::BartelsStewart lyapunov(n);
  MatrixXd a(n, n), c(n, n);
  double residual = CareRelativeResidual(A, N, Q, S);
  if (residual <= options.residual_tolerance) {
    out.converged = true;
    return out;
  }
  for (int k = 0; k < options.max_newton_steps; ++k) {
    const MatrixXd NS = N * S;
    a = A - NS;
    c = Q + S * NS;
    c = 0.5 * (c + c.transpose()).eval();
    double scale = 1.0;
    const int info = lyapunov.Solve(internal::LyapunovForm::kLyapTransposed, a, c, scale);
    ++out.steps;
    if (info != 0) return out;
    for (double re : lyapunov.eigenvalue_real_parts()) {
      if (!(re < 0.0)) return out;  // the current gain does not stabilize: give up
    }
    S = c / scale;
    S = 0.5 * (S + S.transpose()).eval();
    const double new_residual = CareRelativeResidual(A, N, Q, S);
    if (!std::isfinite(new_residual)) return out;
    if (new_residual <= options.residual_tolerance) {
      out.converged = true;
      return out;
    }
    // Round-off floor reached: a step that no longer halves the residual ends the iteration.
    if (new_residual > 0.5 * residual) {
      out.converged = new_residual < 1e3 * options.residual_tolerance;
      return out;
    }
    residual = new_residual;
  }
  return out;
}

CareSolution Finish(const Eigen::Ref<const MatrixXd>& A, const MatrixXd& N,
                    const Eigen::Ref<const MatrixXd>& Q, MatrixXd S, int steps, bool schur,
                    const CareOptions& options) {
  // (schur: whether the Schur method ran; otherwise warm Newton–Kleinman alone.)
  CareSolution sol;
  sol.relative_residual = CareRelativeResidual(A, N, Q, S);
  if (options.compute_closed_loop_poles) {
    const MatrixXd Ac = A - N * S;
    sol.closed_loop_poles = Ac.eigenvalues();
  }
  sol.S = std::move(S);
  sol.newton_steps = steps;
  sol.method = schur ? CareMethod::kSchur : CareMethod::kNewtonKleinman;
  if (!(sol.relative_residual <= 1e-8)) {
    std::ostringstream s;
    s << "care: solution not accurate (relative residual " << sol.relative_residual << ")";
    throw SolverError(s.str());
  }
  for (Eigen::Index i = 0; i < sol.closed_loop_poles.size(); ++i) {
    if (!(sol.closed_loop_poles[i].real() < 0.0)) {
      std::ostringstream s;
      s << "care: closed loop not stable (pole " << sol.closed_loop_poles[i] << ")";
      throw SolverError(s.str(), SolverFailure::kNoController);
    }
  }
  return sol;
}

}  // namespace

bool CareOptions::IsValid(std::string* why) const {
  return CheckSetting("residual_tolerance", residual_tolerance, {0.0, 1e-8, true, false}, why) &&
         CheckSetting("max_newton_steps", max_newton_steps, NumberRule::Count(0, 100), why) &&
         CheckSetting("max_chord_steps", max_chord_steps, NumberRule::Count(0, 1000), why);
}

const char* ToString(CareMethod method) {
  switch (method) {
    case CareMethod::kSchur:
      return "schur";
    case CareMethod::kNewtonKleinman:
      return "newton_kleinman";
    case CareMethod::kChord:
      return "chord";
    case CareMethod::kEigenvectors:
      return "eigenvectors";
  }
  return "unknown";
}

double CareRelativeResidual(const Eigen::Ref<const MatrixXd>& A,
                            const Eigen::Ref<const MatrixXd>& N,
                            const Eigen::Ref<const MatrixXd>& Q,
                            const Eigen::Ref<const MatrixXd>& S) {
  const MatrixXd SA = S * A;
  const MatrixXd SNS = S * N * S;
  const double denom = 2 * SA.norm() + SNS.norm() + Q.norm();
  const double num = (SA.transpose() + SA - SNS + Q).norm();
  return denom > 0 ? num / denom : num;
}

CareSolution CareBySchur(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                  const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R,
                  const CareOptions& options) {
  CheckShapes(A, B, Q, R, options);
  const MatrixXd N = ControlWeightedGramian(B, R);
  MatrixXd S = SolveBySchur(A, N, Q);
  const NewtonOutcome polish = NewtonKleinman(A, N, Q, S, options);
  return Finish(A, N, Q, std::move(S), polish.steps, true, options);
}

CareSolution CareByNewtonKleinman(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                      const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R,
                      const Eigen::Ref<const MatrixXd>& S0, const CareOptions& options) {
  CheckShapes(A, B, Q, R, options);
  const MatrixXd N = ControlWeightedGramian(B, R);
  MatrixXd S = S0;
  const NewtonOutcome warm = NewtonKleinman(A, N, Q, S, options);
  if (warm.converged) return Finish(A, N, Q, std::move(S), warm.steps, false, options);
  S = SolveBySchur(A, N, Q);
  const NewtonOutcome polish = NewtonKleinman(A, N, Q, S, options);
  return Finish(A, N, Q, std::move(S), warm.steps + polish.steps, true, options);
}

namespace {

// CareByChord's iteration; fixed-size storage for n = 10 keeps the many small products
// unrolled. S N S is formed as (S B) R^-1 (S B)' since N = B R^-1 B' has rank m << n.
template <int Nn>
std::optional<CareSolution> CareChordImpl(const Eigen::Ref<const MatrixXd>& A_in,
                                          const Eigen::Ref<const MatrixXd>& B,
                                          const Eigen::Ref<const MatrixXd>& Q_in,
                                          const Eigen::Ref<const MatrixXd>& R,
                                          const Eigen::Ref<const MatrixXd>& S0,
                                          const ModalDecomposition& near_closed_loop,
                                          const CareOptions& options) {
  using Mat = Eigen::Matrix<double, Nn, Nn>;
  const Mat A = A_in, Q = Q_in;
  const MatrixXd N_dynamic = ControlWeightedGramian(B, R);
  const Mat N = N_dynamic;
  const MatrixXd R_inv = R.inverse();
  const double q_norm = Q.norm();
  Mat S = S0;
  const ModalDecomposition* basis = &near_closed_loop;
  ModalDecomposition refreshed;
  CareSolution sol;
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step) {
    const Mat SA = S.lazyProduct(A);
    const MatrixXd SB = S * B;
    const Mat SNS = SB * R_inv * SB.transpose();
    const Mat residual = SA.transpose() + SA - SNS + Q;
    const double denom = 2 * SA.norm() + SNS.norm() + q_norm;
    const double relative = denom > 0 ? residual.norm() / denom : residual.norm();
    if (!std::isfinite(relative)) return std::nullopt;
    const double rate = relative / previous;
    // Done at the target, or at the round-off floor just above it (as in NewtonKleinman).
    if (relative <= options.residual_tolerance ||
        (rate > 0.25 && relative < 1e3 * options.residual_tolerance)) {
      if (options.compute_closed_loop_poles) {
        const MatrixXd Ac = A - N * S;
        sol.closed_loop_poles = Ac.eigenvalues();
        if (!(sol.closed_loop_poles.real().maxCoeff() < 0.0)) return std::nullopt;
      }
      sol.S = S;
      sol.relative_residual = relative;
      sol.chord_steps = step;
      sol.method = CareMethod::kChord;
      if (sol.newton_steps > 0) sol.closed_loop_basis = std::move(refreshed);
      return sol;
    }
    if (!(rate < 1.0) || step == options.max_chord_steps) return std::nullopt;
    // A slow contraction means the frozen closed loop is too far from A - N S: decompose
    // the current one (a Newton step) rather than take many cheap steps.
    if (rate > 0.1) {
      try {
        refreshed = Diagonalize(A - N * S);
      } catch (const SolverError&) {
        return std::nullopt;
      }
      if (!(refreshed.lambda.real().maxCoeff() < 0.0)) return std::nullopt;
      basis = &refreshed;
      ++sol.newton_steps;
    }
    previous = relative;
    S += ModalLyap(*basis, residual);
  }
}

}  // namespace

std::optional<CareSolution> CareByChord(const Eigen::Ref<const MatrixXd>& A,
                                      const Eigen::Ref<const MatrixXd>& B,
                                      const Eigen::Ref<const MatrixXd>& Q,
                                      const Eigen::Ref<const MatrixXd>& R,
                                      const Eigen::Ref<const MatrixXd>& S0,
                                      const ModalDecomposition& near_closed_loop,
                                      const CareOptions& options) {
  CheckShapes(A, B, Q, R, options);
  if (S0.rows() != A.rows() || S0.cols() != A.rows() || near_closed_loop.V.rows() != A.rows()) {
    throw std::invalid_argument("care: warm start does not match the size of A");
  }
  return A.rows() == 10
             ? CareChordImpl<10>(A, B, Q, R, S0, near_closed_loop, options)
             : CareChordImpl<Eigen::Dynamic>(A, B, Q, R, S0, near_closed_loop, options);
}

namespace {

template <int N2>
std::optional<CareSolution> CareByEigenvectorsImpl(const Eigen::Ref<const MatrixXd>& A,
                                                   const Eigen::Ref<const MatrixXd>& B,
                                                   const Eigen::Ref<const MatrixXd>& Q,
                                                   const Eigen::Ref<const MatrixXd>& R,
                                                   const CareOptions& options) {
  const Eigen::Index n = A.rows();
  const MatrixXd N = ControlWeightedGramian(B, R);
  Eigen::Matrix<double, N2, N2> H(2 * n, 2 * n);
  H << A, -N, -0.5 * (Q + Q.transpose()), -A.transpose();
  Eigen::EigenSolver<Eigen::Matrix<double, N2, N2>> eig(H, true);
  if (eig.info() != Eigen::Success) return std::nullopt;
  // The Hamiltonian's spectrum is symmetric about the imaginary axis: exactly n eigenvalues
  // must lie clearly left of it.
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  std::vector<Eigen::Index> stable;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    const double re = eig.eigenvalues()[k].real();
    if (std::abs(re) <= 1e-8 * scale) return std::nullopt;
    if (re < 0.0) stable.push_back(k);
  }
  if (static_cast<Eigen::Index>(stable.size()) != n) return std::nullopt;
  // In Eigen's real pseudo-eigenvectors a pair's eigenvector is x + iy in two adjacent columns
  // (both of them stable), so [X1; X2] spans the same subspace as the real [T1; T2]:
  // S = T2 T1^-1 in real arithmetic, and T1 is the real basis of A - N S.
  const auto& pseudo = eig.pseudoEigenvectors();
  MatrixXd T1(n, n), T2(n, n);
  Eigen::VectorXcd lambda(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    lambda[j] = eig.eigenvalues()[stable[j]];
    const double norm = pseudo.col(stable[j]).head(n).norm();
    if (!(norm > 0.0)) return std::nullopt;
    T1.col(j) = pseudo.col(stable[j]).head(n);
    T2.col(j) = pseudo.col(stable[j]).tail(n);
  }
  ModalDecomposition basis;
  try {
    basis = ModalDecompositionFromRealBasis(T1, lambda);
  } catch (const SolverError&) {
    return std::nullopt;
  }
  // S = T2 T1^-1 is unchanged by scaling the columns of both: scale T2 as the basis did T1.
  for (Eigen::Index j = 0; j < n; ++j) T2.col(j) *= basis.T.col(j).norm() / T1.col(j).norm();
  const double rcond = 1.0 / (basis.T.cwiseAbs().colwise().sum().maxCoeff() *
                              basis.T_inv.cwiseAbs().colwise().sum().maxCoeff());
  if (!(rcond > 1e-10)) return std::nullopt;
  MatrixXd S = T2 * basis.T_inv;
  // S is symmetric for the exact stable subspace; eigenvectors of a badly scaled Hamiltonian
  // leave an antisymmetric part (1e-4 of S seen in extreme designs) that the polish removes,
  // which is the real test: it gives up when it does not converge.
  S = 0.5 * (S + S.transpose()).eval();
  std::optional<CareSolution> sol = CareByChord(A, B, Q, R, S, basis, options);
  if (!sol) return sol;
  sol->method = CareMethod::kEigenvectors;
  // Unless the polish refreshed it, the basis decomposes A - N S of the start, a polish step away.
  if (sol->newton_steps == 0) sol->closed_loop_basis = std::move(basis);
  return sol;
}

}  // namespace

std::optional<CareSolution> CareByEigenvectors(const Eigen::Ref<const MatrixXd>& A,
                                               const Eigen::Ref<const MatrixXd>& B,
                                               const Eigen::Ref<const MatrixXd>& Q,
                                               const Eigen::Ref<const MatrixXd>& R,
                                               const CareOptions& options) {
  CheckShapes(A, B, Q, R, options);
  return A.rows() == 10 ? CareByEigenvectorsImpl<20>(A, B, Q, R, options)
                        : CareByEigenvectorsImpl<Eigen::Dynamic>(A, B, Q, R, options);
}

Eigen::MatrixXd CareSensitivity(const ModalDecomposition& closed_loop,
                                const Eigen::Ref<const Eigen::MatrixXd>& S,
                                const Eigen::Ref<const Eigen::MatrixXd>& dA,
                                const Eigen::Ref<const Eigen::MatrixXd>& dN,
                                const Eigen::Ref<const Eigen::MatrixXd>& dQ) {
  const MatrixXd SdA = S * dA;
  // dN = 0 along every direction that leaves B and R alone (the Bouc-Wen coefficients of the
  // fixed point's Jacobian, most design fields): no S dN S for it.
  MatrixXd C = dN.cwiseAbs().maxCoeff() > 0.0 ? MatrixXd(SdA.transpose() + SdA - S * dN * S + dQ)
                                              : MatrixXd(SdA.transpose() + SdA + dQ);
  C = 0.5 * (C + C.transpose()).eval();
  const MatrixXd dS = ModalLyap(closed_loop, C);
  return 0.5 * (dS + dS.transpose());
}

LqrSolution Lqr(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R) {
  CareSolution care = CareBySchur(A, B, Q, R);
  LqrSolution out;
  out.K = R.llt().solve(B.transpose() * care.S);
  out.S = std::move(care.S);
  out.E = std::move(care.closed_loop_poles);
  return out;
}

}  // namespace halfcar
