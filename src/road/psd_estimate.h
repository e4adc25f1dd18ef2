#pragma once
// Welch's estimate of the one-sided power spectral density of a uniformly sampled record:
// Hann-windowed segments with 50 % overlap, segment mean removed, periodograms averaged.
// Normalized per rad/s so that the integral of psd over [0, pi / h] is the variance
// (multiply by 2 pi for per-Hz values).
#include <Eigen/Core>

namespace halfcar {

struct PsdEstimate {
  Eigen::VectorXd frequency;  // [rad/s] 0, dw, ..., pi / h (segment_length / 2 + 1 values)
  Eigen::VectorXd psd;        // [unit^2 / (rad/s)] one-sided
  int segments = 0;           // number of averaged periodograms
};

// `samples` spaced `h` [s]; `segment_length` >= 8 and <= samples.size() (throws
// std::invalid_argument otherwise).
PsdEstimate WelchPsd(const Eigen::Ref<const Eigen::VectorXd>& samples, double h,
                     int segment_length);

}  // namespace halfcar
