#include "numerics/anderson.h"

#include <Eigen/QR>

namespace halfcar {

void AndersonMixer::Reset() {
  has_previous_ = false;
  dx_.clear();
  df_.clear();
}

Eigen::VectorXd AndersonMixer::Next(const Eigen::VectorXd& x, const Eigen::VectorXd& f) {
  if (has_previous_) {
    dx_.push_back(x - x_prev_);
    df_.push_back(f - f_prev_);
    if (static_cast<int>(dx_.size()) > depth_) {
      dx_.pop_front();
      df_.pop_front();
    }
  }
  x_prev_ = x;
  f_prev_ = f;
  has_previous_ = true;
  if (dx_.empty()) return x + mixing_ * f;

  const Eigen::Index m = static_cast<Eigen::Index>(dx_.size());
  Eigen::MatrixXd DX(x.size(), m), DF(x.size(), m);
  for (Eigen::Index j = 0; j < m; ++j) {
    DX.col(j) = dx_[j];
    DF.col(j) = df_[j];
  }
  // Least squares min ||f - DF gamma||; rank-revealing QR drops collinear history. The
  // threshold is set before the decomposition: the orthogonal factor Z is built for the rank
  // found then, and a threshold set afterwards lowers the rank the solve uses to one whose
  // Z part was never computed (Eigen reads it uninitialized: the result then depended on
  // what the heap held before).
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(DF.rows(), DF.cols());
  cod.setThreshold(1e-12);
  cod.compute(DF);
  const Eigen::VectorXd gamma = cod.solve(f);
  return x + mixing_ * f - (DX + mixing_ * DF) * gamma;
}

}  // namespace halfcar
