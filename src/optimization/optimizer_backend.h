#pragma once
// The libraries a study's optimizer block can name, behind one interface: the name (the
// block's "library"), its algorithms, whether an algorithm uses gradients, and one run in
// unit coordinates with every evaluation through an EvaluationTracker. They are registered
// in one place, OptimizerBackends() in optimizer_backend.cc; docs/architecture.md says how to
// add one.
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "optimization/evaluation_tracker.h"
#include "optimization/optimizer.h"

namespace halfcar::internal {

class OptimizerBackend {
 public:
  virtual ~OptimizerBackend() = default;
  // The optimizer block's "library" ("ipopt", "nlopt").
  virtual std::string_view name() const = 0;
  // Whether the block names an algorithm (NLopt's "algorithm"), and the one it takes when the
  // block names none ("" for a backend without algorithms).
  virtual bool takes_algorithm() const { return false; }
  virtual std::string default_algorithm() const { return ""; }
  // "" if `algorithm` is one of the backend's, else the message listing what is allowed.
  virtual std::string CheckAlgorithm(const std::string& algorithm) const;
  virtual bool UsesGradient(const std::string& algorithm) const = 0;
  // Loads what a run needs; throws InstallationError when it is missing (before a study
  // creates any file).
  virtual void Require() const {}
  // One run from `start_unit` within options' budget and tolerances; `seed` for stochastic
  // algorithms. An exception from an evaluation stops the run and is rethrown.
  virtual RunStatus Run(EvaluationTracker& tracker, GradientProvider& gradient,
                        const Eigen::VectorXd& start_unit, const OptimizerOptions& options,
                        unsigned seed) const = 0;
};

// Every registered backend, in the order the docs and messages list them.
std::span<const OptimizerBackend* const> OptimizerBackends();
// The backend named `name`; nullptr if none is.
const OptimizerBackend* FindOptimizerBackend(std::string_view name);
// The backend of `options.library`; throws std::invalid_argument if none is registered.
const OptimizerBackend& BackendOf(const OptimizerOptions& options);

// The backends (ipopt_backend.cc, nlopt_backend.cc).
const OptimizerBackend& IpoptBackend();
const OptimizerBackend& NloptBackend();

}  // namespace halfcar::internal
