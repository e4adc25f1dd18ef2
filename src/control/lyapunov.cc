#include "control/lyapunov.h"

#include <stdexcept>
#include <string>

#include "base/errors.h"
#include "control/slicot.h"

namespace halfcar {

Eigen::MatrixXd Lyap(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) {
    throw std::invalid_argument("Lyap: A and Q must be square and of equal size");
  }
  if (n == 0) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd a = A;
  Eigen::MatrixXd c = 0.5 * (Q + Q.transpose());
  double scale = 1.0;
  const int info = internal::BartelsStewart(n).Solve(internal::LyapunovForm::kLyap, a, c, scale);
  if (info < 0) throw std::logic_error("Lyap: SB03MD argument " + std::to_string(-info));
  if (info > 0 && info <= n) {
    throw SolverError("lyap: real Schur form of A could not be computed (QR failed)");
  }
  if (info == n + 1) {
    throw SolverError(
        "lyap: A has eigenvalues with lambda_i + lambda_j ~ 0, the Lyapunov equation is "
        "singular (A not stable)");
  }
  Eigen::MatrixXd X = c / scale;
  return 0.5 * (X + X.transpose());
}

double LyapunovRelativeResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                const Eigen::Ref<const Eigen::MatrixXd>& X) {
  const Eigen::MatrixXd AX = A * X;
  const double denom = 2 * AX.norm() + Q.norm();
  const double num = (AX + AX.transpose() + Q).norm();
  return denom > 0 ? num / denom : num;
}

namespace internal {

BartelsStewart::BartelsStewart(int n)
    : n_(n), u_(n, n), wr_(n), wi_(n), dwork_(2 * n * n + 3 * n + 16), iwork_(n * n) {}

int BartelsStewart::Solve(LyapunovForm form, Eigen::MatrixXd& a, Eigen::MatrixXd& c,
                          double& scale) {
  if (a.rows() != n_ || a.cols() != n_ || c.rows() != n_ || c.cols() != n_) {
    throw std::invalid_argument("BartelsStewart: matrices do not match its size");
  }
  const int ldwork = static_cast<int>(dwork_.size());
  double sep = 0.0, ferr = 0.0;
  int info = 0;
  scale = 1.0;
  // SB03MD solves op(A)' X + X op(A) = scale C: C = -Q (exact), op(A) = A' for lyap(A, Q).
  c = -c;
  slicot::sb03md("C", "X", "N", form == LyapunovForm::kLyap ? "T" : "N", &n_, a.data(), &n_, u_.data(), &n_,
                 c.data(), &n_, &scale, &sep, &ferr, wr_.data(), wi_.data(), iwork_.data(),
                 dwork_.data(), &ldwork, &info, 1, 1, 1, 1);
  return info;
}

}  // namespace internal

}  // namespace halfcar
