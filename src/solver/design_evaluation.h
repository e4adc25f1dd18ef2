#pragma once
// One evaluation of a design, the one every command, study task, MPI rank and Python call
// makes: the equivalent-linear fixed point, the ISO 2631-1 weighted responses, and every
// output of the output table (solver/output_table.h) in its layout's order, with their exact
// derivatives when asked. A C++ program that links halfcar::solver gets every number
// `halfcar evaluate` prints.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/design_parameter.h"
#include "solver/output_table.h"
#include "solver/sensitivity.h"
#include "solver/statistical_linearization.h"

namespace halfcar {

struct DesignEvaluation {
  std::shared_ptr<const OutputLayout> layout;
  std::vector<double> values;  // layout->value_count(), in layout order
  // Exact derivatives of the differentiable outputs (layout->differentiable(), in that
  // order) with respect to `parameters`: one row per output, one column per parameter; empty
  // without parameters.
  std::vector<DesignParameter> parameters;
  Eigen::MatrixXd gradient;
  EquivalentLinearSolution solution;  // the fixed point and its controller
  Eigen::Matrix3d weighted_covariance = Eigen::Matrix3d::Zero();  // of the ISO 2631-1
                                                                  // weighted body outputs

  // The value of entry `entry` of the layout (its first, for a matrix).
  double value(int entry) const {
    return values[static_cast<size_t>(layout->entries()[static_cast<size_t>(entry)].offset)];
  }
};

// Throws SolverError when the fixed point fails (as SolveEquivalentLinearization) or, with
// `gradient` parameters, when the derivatives do not exist (as ComputeDesignSensitivity);
// std::invalid_argument when !options.IsValid().
//
// `gradient_outputs` (JSON Pointers of the layout's entries) restricts the derivatives to
// those outputs: their rows of `gradient` are filled, the others are NaN, and pointers with
// no derivative row are ignored. A study reads only its objectives and constraints; their
// gradients come by ComputeReducedSensitivity, whose adjoint costs a backward pass per
// output rather than a forward pass per parameter. Empty: every differentiable output, by
// the forward pass.
DesignEvaluation EvaluateDesign(const Design& design, const LinearizationOptions& options,
                                const std::vector<DesignParameter>& gradient = {},
                                const std::vector<std::string>& gradient_outputs = {});

// The statistics of the response outputs for the Gaussian response with output covariance
// `covariance` (output:: rows), weighted body covariance `weighted` (response/ride_metrics.h)
// and LQR performance index `performance_index`: what the evaluate document's response
// outputs are made of, and the band-limited reference of a Monte Carlo check.
ResponseStatistics<double> GaussianResponseStatistics(const Design& design,
                                                      const Eigen::MatrixXd& covariance,
                                                      const Eigen::Matrix3d& weighted,
                                                      double performance_index);

}  // namespace halfcar
