#pragma once
// A single-input single-output linear filter in state-space form,
//   w' = A w + B y,   f = C w + D y,
// with its second-order building block and the series connection. Filters enter the
// spectral response as extra states (response/filtered_response.h), so the weighted rms is
// exact, with no frequency grid.
#include <complex>

#include <Eigen/Core>

namespace halfcar {

struct LinearFilter {
  Eigen::MatrixXd A;     // m x m
  Eigen::VectorXd B;     // m
  Eigen::RowVectorXd C;  // m
  double D = 0;

  Eigen::Index order() const { return A.rows(); }
  // C (i omega I - A)^-1 B + D, omega in rad/s.
  std::complex<double> Response(double omega) const;
};

// H(s) = (b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0), a0 > 0, a1 > 0. The states are scaled by
// sqrt(a0) so that the realization stays balanced for poles of very different magnitude
// (the ISO weightings span 0.4 Hz to 100 Hz).
LinearFilter SecondOrderSection(double b2, double b1, double b0, double a1, double a0);

// `first` then `second`: y -> first -> second -> f.
LinearFilter Series(const LinearFilter& first, const LinearFilter& second);


// The filter for an input sampled every h and linear between samples (first-order hold),
// discretized exactly by the matrix exponential of the state equations extended by the
// input and its slope:
//   w_{n+1} = Phi w_n + Gamma0 y_n + Gamma1 (y_{n+1} - y_n),   f_n = C w_n + D y_n.
// Exact for piecewise-linear input; for a sampled broadband signal its error is the
// interpolation's, O(h^2), like the trapezoidal rule's.
struct DiscreteFilter {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma0, Gamma1;
  Eigen::RowVectorXd C;
  double D = 0;
  double h = 0;
};

DiscreteFilter DiscretizeFirstOrderHold(const LinearFilter& filter, double h);

}  // namespace halfcar
