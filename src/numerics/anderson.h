#pragma once
// Anderson acceleration (type II, Walker & Ni 2011) of a fixed-point iteration x = g(x):
// the next iterate mixes the last m iterates so that the linearized residual is least in the
// 2-norm. For a small smooth map it converges superlinearly where plain relaxation is linear.
#include <deque>

#include <Eigen/Core>

namespace halfcar {

class AndersonMixer {
 public:
  // depth m >= 1 previous differences; mixing beta in (0, 1] relaxes each step.
  AndersonMixer(int depth, double mixing) : depth_(depth), mixing_(mixing) {}

  // x_k and its residual f_k = g(x_k) - x_k; returns x_{k+1}.
  Eigen::VectorXd Next(const Eigen::VectorXd& x, const Eigen::VectorXd& f);
  // Forgets the history (after a rejected step).
  void Reset();

 private:
  int depth_;
  double mixing_;
  bool has_previous_ = false;
  Eigen::VectorXd x_prev_, f_prev_;
  std::deque<Eigen::VectorXd> dx_, df_;
};

}  // namespace halfcar
