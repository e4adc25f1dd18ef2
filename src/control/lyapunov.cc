#include "control/lyapunov.h"

#include <string>
#include <vector>

#include "control/slicot.h"
#include "io/errors.h"

namespace halfcar {

Eigen::MatrixXd Lyap(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) {
    throw std::invalid_argument("Lyap: A and Q must be square and of equal size");
  }
  if (n == 0) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd a = A;
  Eigen::MatrixXd u(n, n);
  // SB03MD with TRANA = 'T' solves A X + X A' = scale C.
  Eigen::MatrixXd c = -0.5 * (Q + Q.transpose());
  double scale = 1.0, sep = 0.0, ferr = 0.0;
  std::vector<double> wr(n), wi(n);
  std::vector<int> iwork(n * n);
  const int ldwork = 2 * n * n + 3 * n + 16;
  std::vector<double> dwork(ldwork);
  int info = 0;
  sb03md_("C", "X", "N", "T", &n, a.data(), &n, u.data(), &n, c.data(), &n, &scale, &sep, &ferr,
          wr.data(), wi.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1);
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

}  // namespace halfcar
