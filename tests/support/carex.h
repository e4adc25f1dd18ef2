#pragma once
// SLICOT's CAREX collection of continuous-time algebraic Riccati equations (Abels & Benner,
// SLICOT Working Note 1999-14), made by its generator BB01AD in Debian's libslicot,
//   A' X + X A - X N X + Q = 0,   N = B R^-1 B',
// and the yardsticks of an answer (docs/method.md §3, "The Riccati routes on CAREX"): the
// example's conditioning, the residual in long double and a long-double reference solution.
// BB01AD makes 15 examples without its data files: 1.1, 1.2, 2.1-2.8, 3.1, 3.2, 4.1-4.3 at
// their default parameters, and group 2 at any parameter. Used by the Riccati routes' test and
// by the installed-package consumer: it needs Eigen and SLICOT only.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace halfcar::testing {

struct CarexExample {
  int group = 0, number = 0;
  bool default_parameter = true;
  double parameter = 0;  // group 2's epsilon (BB01AD's DPAR(1)), as used
  std::string name;      // "2.3", or "2.3 eps=1e8" off the default
  std::string note;      // BB01AD's description: source and what makes it hard
  Eigen::MatrixXd A, B, Q, R;
  std::optional<Eigen::MatrixXd> X;  // the known stabilizing solution, where BB01AD has one
};

// Example group.number at its default parameters. Throws std::runtime_error naming the
// example when BB01AD reports an error (INFO != 0).
CarexExample GenerateCarex(int group, int number);
// Group 2's example `number` with epsilon = `parameter`.
CarexExample GenerateCarex(int group, int number, double parameter);

// The 15 examples without data files at their default parameters, in the collection's order.
std::vector<CarexExample> CarexDefaults();

// N = B R^-1 B' in double, as an answer's residual is judged.
Eigen::MatrixXd CarexControlGramian(const CarexExample& e);

// ||A'X + XA - XNX + Q||_F / (||A'X||_F + ||XA||_F + ||XNX||_F + ||Q||_F) (the measure of
// control/riccati.h's CareRelativeResidual) with N formed and every product taken in long
// double: the residual of X itself, not of the rounding in computing it. NaN when R is not
// positive definite.
double CarexLongDoubleResidual(const CarexExample& e, const Eigen::MatrixXd& X);

// The stabilizing solution in long double (64-bit significand, unit round-off 5.4e-20) by
// Newton–Kleinman from the stabilizing start X0, each Lyapunov equation solved in the complex
// Schur form of the closed loop: another algorithm than SLICOT's and 2000 times the precision.
// Steps run until X stops changing; nullopt when a closed loop is not stable. *change, an
// estimate of its error: the last relative change of X when Newton converged (below 1e-18),
// else the largest of the last three (the round-off the iteration stalled at).
std::optional<Eigen::MatrixXd> CarexLongDoubleSolution(const CarexExample& e,
                                                       const Eigen::MatrixXd& X0,
                                                       double* change);

// How well the data determine the solution X, and how much a residual says about the error.
struct CarexConditioning {
  // Byers' condition number (||Theta|| ||A|| + ||Omega^-1|| ||Q|| + ||Pi|| ||N||) / ||X||,
  // Omega(W) = Ac' W + W Ac, Ac = A - N X, as SLICOT's SB02QD estimates it (1-norm estimator
  // over Lyapunov solves): the relative change of X per relative change of the data.
  double condition = 0;
  // sep(Ac', -Ac) = 1 / ||Omega^-1|| (SB02QD): how far the closed loop is from the axis.
  double sep = 0;
  // The relative error a relative residual rho leaves, error <= residual_condition * rho to
  // first order: (2 ||XA|| + ||XNX|| + ||Q||) / (sep ||X||).
  double residual_condition = 0;
  // (2 || |X| |A| || + || |X| |N| |X| || + ||Q||) / (2 ||XA|| + ||XNX|| + ||Q||) >= 1: how
  // much larger the rounding of the products (bounded entry by entry through |X| |A|) can be
  // than the terms the residual is measured against, for badly scaled A and X.
  double scaling = 1;
  // (2 ||A|| ||X|| + ||N|| ||X||^2 + ||Q||) / (2 ||XA|| + ||XNX|| + ||Q||) >= scaling: the
  // same through the norms, what orthogonal transformations of A (Schur forms) can leave.
  double normwise_scaling = 1;
  // ||R|| ||R^-1||: forming N = B R^-1 B' in double changes N by about u times this.
  double control_weight_condition = 1;
};
// Infinite condition numbers and zero sep when the closed loop of X is not asymptotically
// stable or the estimate fails.
CarexConditioning EstimateCarexConditioning(const CarexExample& e, const Eigen::MatrixXd& X);

// The residual an answer may have: 1e-12, plus what rounding the products and forming N
// leave, 10 u (scaling + control_weight_condition). `orthogonal`: the answer comes from Schur
// forms of A or of the Hamiltonian (SB02MD, SB03MD), whose orthogonal transformations mix
// the scales of badly scaled data: at least 10 u normwise_scaling, up to the 1e-8 above which
// CareBySchur throws.
double CarexResidualBound(const CarexConditioning& c, bool orthogonal);
// The error an answer with relative residual `residual` may have against the solution:
// 10 (condition u control_weight_condition + residual_condition (residual + u)), what the
// rounding of the data and the answer's own residual explain. Where the solution's closed
// loop lies on the imaginary axis (infinite condition; 2.5 at eps = 0, poles +-i, a double
// eigenvalue pair of the Hamiltonian) there is only the limit of stabilizing solutions, which
// a change delta of the data moves by about sqrt(delta): 10 sqrt(residual + u).
double CarexErrorBound(const CarexConditioning& c, double residual);

}  // namespace halfcar::testing
