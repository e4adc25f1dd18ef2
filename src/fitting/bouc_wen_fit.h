#pragma once
// Least-squares fit of the Bouc–Wen spring (fit_parameters.h) to measured loops, all loops
// sharing the spring parameters, each with its own initial z. Ceres Levenberg–Marquardt on
// the force residual with automatic derivatives through the z integration, box bounds,
// optional robust loss, several starts from the grid initializer (and the user's guess).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fitting/fit_options.h"
#include "fitting/fit_quality.h"
#include "fitting/loop_data.h"

namespace halfcar {

struct StartReport {
  std::string source;        // "initial" (the user's guess) or "grid <rank>"
  double initial_cost = 0;   // [N^2] Ceres cost (half sum of squared, loss-weighted residuals)
  double final_cost = 0;
  int iterations = 0;
  std::string termination;
};

struct FitResult {
  SharedVector parameters{};
  SharedVector std_errors{};              // NaN for fixed parameters
  std::array<bool, fit_parameter::kNumShared> fixed{};
  Gauge gauge;
  std::vector<double> initial_z;          // [m] per loop
  std::vector<double> initial_z_std_error;  // NaN when fixed
  bool initial_z_fixed = false;
  // Correlation of the estimated parameters, in the order of `estimated_names`.
  std::vector<std::string> estimated_names;
  Eigen::MatrixXd correlation;
  bool covariance_available = false;
  double residual_sigma = 0.0;            // [N] sqrt(sum r^2 / (samples - estimated))
  // Smallest / largest singular value of the column-normalized Jacobian.
  double reciprocal_condition = 0.0;
  std::vector<FitQuality> loop_quality;
  FitQuality overall;
  std::vector<std::vector<double>> model_force;  // [N] fitted force at each sample, per loop
  // Solver summary of the best start.
  std::string brief_report;
  std::string termination;
  bool converged = false;                 // Ceres reported CONVERGENCE
  int iterations = 0;                     // of the best start
  int total_iterations = 0;               // over all starts
  double solve_seconds = 0.0;             // wall time of all starts
  std::vector<StartReport> starts;
  std::vector<std::string> warnings;
};

// Throws SolverError when no start produced a usable (finite) solution, InstallationError
// when the fit plugin (halfcar_ceres_fit.so, which holds the Ceres solve) cannot be loaded.
FitResult FitBoucWen(const std::vector<LoopData>& loops, const FitOptions& options);

// Model force of `loop` for parameters `p` and initial z (the fit's discretization).
std::vector<double> ModelForce(const LoopData& loop, const SharedVector& p, double initial_z);

}  // namespace halfcar
