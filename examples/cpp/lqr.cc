// LQR and the Riccati equation on your own matrices, with MATLAB's names: [K, S, E] =
// lqr(A, B, Q, R) and care. A double integrator, whose gain has a closed form, and an active
// quarter car. Links halfcar::control.
#include <cmath>
#include <complex>
#include <cstdio>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "base/errors.h"
#include "control/riccati.h"

int main() {
  using namespace halfcar;
  using Eigen::MatrixXd;
  try {
    // x = [position, velocity], u = force; J = integral of x'x + u^2: K = [1, sqrt(3)].
    MatrixXd A(2, 2), B(2, 1), Q = MatrixXd::Identity(2, 2), R(1, 1);
    A << 0, 1,
         0, 0;
    B << 0, 1;
    R << 1;
    const LqrSolution lqr = Lqr(A, B, Q, R);
    std::printf("double integrator: K = [%.15g, %.15g], closed form [1, %.15g]\n", lqr.K(0, 0),
                lqr.K(0, 1), std::sqrt(3.0));
    const bool closed_form =
        std::abs(lqr.K(0, 0) - 1) <= 1e-13 && std::abs(lqr.K(0, 1) - std::sqrt(3.0)) <= 1e-13;

    // Active quarter car: x = [stroke, body velocity, tyre deflection, wheel velocity], u the
    // actuator force between body and wheel; J weighs stroke and tyre deflection against force.
    const double ms = 365, mu = 40, k = 20000, c = 1300, kt = 175500;  // kg, N/m, N s/m
    MatrixXd Aq(4, 4), Bq(4, 1), Qq = MatrixXd::Zero(4, 4), Rq(1, 1);
    Aq << 0, 1, 0, -1,
          -k / ms, -c / ms, 0, c / ms,
          0, 0, 0, 1,
          k / mu, c / mu, -kt / mu, -c / mu;
    Bq << 0, 1 / ms, 0, -1 / mu;
    Qq(0, 0) = 10;  // 1/m^2
    Qq(2, 2) = 10;
    Rq << 0.5e-8;   // 1/N^2
    // The eigenvector method is about twice as fast as the Schur method and declines (nullopt)
    // where it would be unreliable; the Schur method then solves it.
    std::optional<CareSolution> care = CareByEigenvectors(Aq, Bq, Qq, Rq);
    if (!care) care = CareBySchur(Aq, Bq, Qq, Rq);
    const MatrixXd K = Rq.llt().solve(Bq.transpose() * care->S);
    std::printf("quarter car: CARE by %s, relative residual %.2g\n", ToString(care->method),
                care->relative_residual);
    std::printf("  K = [%.6g, %.6g, %.6g, %.6g]\n", K(0, 0), K(0, 1), K(0, 2), K(0, 3));
    std::printf("  closed-loop poles:");
    bool stable = true;
    for (const std::complex<double>& pole : care->closed_loop_poles) {
      std::printf(" %.4g%+.4gi", pole.real(), pole.imag());
      stable = stable && pole.real() < 0;
    }
    std::printf("\n");
    const LqrSolution schur = Lqr(Aq, Bq, Qq, Rq);  // by the Schur method
    const double agreement = (K - schur.K).norm() / schur.K.norm();
    std::printf("  gain against lqr's (Schur method): relative difference %.2g\n", agreement);
    return closed_form && stable && agreement <= 1e-10 ? 0 : 1;
  } catch (const SolverError& e) {  // no stabilizing solution
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const InstallationError& e) {  // the SLICOT plugin is missing
    std::fprintf(stderr, "%s\n", e.what());
    return 4;
  }
}
