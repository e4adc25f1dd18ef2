#pragma once
// Continuous Lyapunov equation, MATLAB's lyap(A, Q):   A X + X A' + Q = 0.
// Solved by the Bartels–Stewart method (SLICOT SB03MD, real Schur form of A).
#include <vector>

#include <Eigen/Core>

namespace halfcar {

// A: n x n, Q: n x n symmetric. Returns the symmetric solution X. Throws SolverError when A
// has eigenvalues with lambda_i + lambda_j ~ 0 (the equation is singular or nearly so).
Eigen::MatrixXd Lyap(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q);

// Relative residual ||A X + X A' + Q||_F / (2 ||A X||_F + ||Q||_F).
double LyapunovRelativeResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                const Eigen::Ref<const Eigen::MatrixXd>& X);

namespace internal {

// Which of the two forms of the Lyapunov equation (the project's one sign convention:
// "+ Q = 0"): MATLAB's lyap(A, Q), or lyap(A', Q).
enum class LyapunovForm {
  kLyap,            // A X + X A' + Q = 0
  kLyapTransposed,  // A' X + X A + Q = 0
};

// SLICOT SB03MD (Bartels–Stewart: real Schur form of A, then a triangular solve), with its
// workspace kept across solves of one size n (the Newton–Kleinman loop solves several).
// On entry `q` holds Q (symmetric); on return `a` holds the real Schur form of A and `q` the
// solution times `scale` (0 < scale <= 1, which SB03MD uses to avoid overflow): X = q / scale.
// Returns SB03MD's INFO: 0 success, 1..n QR failed, n + 1 eigenvalues with
// lambda_i + lambda_j ~ 0.
class BartelsStewart {
 public:
  explicit BartelsStewart(int n);
  int Solve(LyapunovForm form, Eigen::MatrixXd& a, Eigen::MatrixXd& q, double& scale);
  // Real parts of A's eigenvalues after a Solve (from the Schur form).
  const std::vector<double>& eigenvalue_real_parts() const { return wr_; }

 private:
  int n_;
  Eigen::MatrixXd u_;
  std::vector<double> wr_, wi_, dwork_;
  std::vector<int> iwork_;
};

}  // namespace internal

}  // namespace halfcar
