#include "control/riccati.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "control/slicot.h"
#include "io/errors.h"

namespace halfcar {

namespace {

using Eigen::MatrixXd;

void CheckShapes(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                 const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R) {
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
  sb02md_("C", "D", "U", "G", "S", &n, a.data(), &n, g.data(), &n, q.data(), &n, &rcond,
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
          "imaginary axis: (A, B) not stabilizable or (Q, A) has an undetectable mode there)");
    case 5:
      throw SolverError("care: no stabilizing solution (U11 singular to working precision)");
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
  std::vector<double> wr(n), wi(n);
  std::vector<int> iwork(n * n);
  const int ldwork = 2 * n * n + 3 * n + 16;
  std::vector<double> dwork(ldwork);
  MatrixXd a(n, n), u(n, n), c(n, n);
  double residual = CareRelativeResidual(A, N, Q, S);
  if (residual <= options.residual_tolerance) {
    out.converged = true;
    return out;
  }
  for (int k = 0; k < options.max_newton_steps; ++k) {
    const MatrixXd NS = N * S;
    a = A - NS;
    c = -(Q + S * NS);
    c = 0.5 * (c + c.transpose()).eval();
    double scale = 1.0, sep = 0.0, ferr = 0.0;
    int info = 0;
    // TRANA = 'N': a' X + X a = scale c.
    sb03md_("C", "X", "N", "N", &n, a.data(), &n, u.data(), &n, c.data(), &n, &scale, &sep,
            &ferr, wr.data(), wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
    ++out.steps;
    if (info != 0) return out;
    for (int i = 0; i < n; ++i) {
      if (!(wr[i] < 0.0)) return out;  // the current gain does not stabilize: give up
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
  CareSolution sol;
  sol.relative_residual = CareRelativeResidual(A, N, Q, S);
  if (options.compute_closed_loop_poles) {
    const MatrixXd Ac = A - N * S;
    sol.closed_loop_poles = Ac.eigenvalues();
  }
  sol.S = std::move(S);
  sol.newton_steps = steps;
  sol.used_schur = schur;
  if (!(sol.relative_residual <= 1e-8)) {
    std::ostringstream s;
    s << "care: solution not accurate (relative residual " << sol.relative_residual << ")";
    throw SolverError(s.str());
  }
  for (Eigen::Index i = 0; i < sol.closed_loop_poles.size(); ++i) {
    if (!(sol.closed_loop_poles[i].real() < 0.0)) {
      std::ostringstream s;
      s << "care: closed loop not stable (pole " << sol.closed_loop_poles[i] << ")";
      throw SolverError(s.str());
    }
  }
  return sol;
}

}  // namespace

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

CareSolution Care(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                  const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R,
                  const CareOptions& options) {
  CheckShapes(A, B, Q, R);
  const MatrixXd N = ControlWeightedGramian(B, R);
  MatrixXd S = SolveBySchur(A, N, Q);
  const NewtonOutcome polish = NewtonKleinman(A, N, Q, S, options);
  return Finish(A, N, Q, std::move(S), polish.steps, true, options);
}

CareSolution CareWarm(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                      const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R,
                      const Eigen::Ref<const MatrixXd>& S0, const CareOptions& options) {
  CheckShapes(A, B, Q, R);
  const MatrixXd N = ControlWeightedGramian(B, R);
  MatrixXd S = S0;
  const NewtonOutcome warm = NewtonKleinman(A, N, Q, S, options);
  if (warm.converged) return Finish(A, N, Q, std::move(S), warm.steps, false, options);
  S = SolveBySchur(A, N, Q);
  const NewtonOutcome polish = NewtonKleinman(A, N, Q, S, options);
  return Finish(A, N, Q, std::move(S), warm.steps + polish.steps, true, options);
}

LqrSolution Lqr(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const MatrixXd>& B,
                const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const MatrixXd>& R) {
  CareSolution care = Care(A, B, Q, R);
  LqrSolution out;
  out.K = R.llt().solve(B.transpose() * care.S);
  out.S = std::move(care.S);
  out.E = std::move(care.closed_loop_poles);
  return out;
}

}  // namespace halfcar
