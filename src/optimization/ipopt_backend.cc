#include "optimization/ipopt_backend.h"

#include <exception>
#include <mutex>
#include <string>

#include "base/errors.h"
#include "base/plugin_loader.h"
#include "optimization/ipopt_plugin_abi.h"
#include "optimization/optimizer_backend.h"

namespace halfcar::internal {
namespace {

// Ipopt's sequential MUMPS keeps state in globals, so two runs must never be inside Ipopt at
// once: a run holds this lock except while its designs are evaluated (which is nearly all
// of its time), so runs on several threads still evaluate side by side.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

// Releases the run's hold on Ipopt for the lifetime of the object.
class OutsideIpopt {
 public:
  explicit OutsideIpopt(std::unique_lock<std::mutex>& lock) : lock_(lock) { lock_.unlock(); }
  ~OutsideIpopt() { lock_.lock(); }
  OutsideIpopt(const OutsideIpopt&) = delete;
  OutsideIpopt& operator=(const OutsideIpopt&) = delete;

 private:
  std::unique_lock<std::mutex>& lock_;
};

// The host side of HalfcarIpoptRequest: the problem in unit coordinates, evaluated through the
// point cache outside the Ipopt lock. An exception stays here (error) and stops the run at
// the next iteration; RunIpopt rethrows it.
class UnitBoxHost {
 public:
  UnitBoxHost(EvaluationTracker& tracker, GradientProvider& gradient,
              std::unique_lock<std::mutex>& ipopt_lock, int n)
      : tracker_(tracker), cache_(tracker, gradient), lock_(ipopt_lock), n_(n) {}

  bool stopped_by_budget() const { return stopped_by_budget_; }
  bool stopped_by_time() const { return stopped_by_time_; }
  const std::exception_ptr& error() const { return error_; }

  static int Objective(void* host, const double* x, double* value) {
    return static_cast<UnitBoxHost*>(host)->Guarded([&](UnitBoxHost& h) {
      const ProblemEvaluation& evaluation = h.At(x);
      if (!evaluation.ok) return false;
      *value = h.tracker_.ScaledObjective(evaluation);
      return true;
    });
  }
  static int ObjectiveGradient(void* host, const double* x, double* gradient) {
    return static_cast<UnitBoxHost*>(host)->Guarded([&](UnitBoxHost& h) {
      const Eigen::MatrixXd* jacobian = h.JacobianAt(x);
      if (jacobian == nullptr) return false;
      Eigen::Map<Eigen::VectorXd>(gradient, h.n_) = h.tracker_.ObjectiveGradient(*jacobian);
      return true;
    });
  }
  static int Constraints(void* host, const double* x, double* values) {
    return static_cast<UnitBoxHost*>(host)->Guarded([&](UnitBoxHost& h) {
      const ProblemEvaluation& evaluation = h.At(x);
      if (!evaluation.ok) return false;
      Eigen::Map<Eigen::VectorXd>(values, h.tracker_.inequality_count()) =
          h.tracker_.ScaledInequalities(evaluation);
      return true;
    });
  }
  static int ConstraintJacobian(void* host, const double* x, double* values) {
    return static_cast<UnitBoxHost*>(host)->Guarded([&](UnitBoxHost& h) {
      const Eigen::MatrixXd* jacobian = h.JacobianAt(x);
      if (jacobian == nullptr) return false;
      const Eigen::MatrixXd g = h.tracker_.InequalityJacobian(*jacobian);
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values, g.rows(), g.cols()) = g;
      return true;
    });
  }
  static int KeepGoing(void* host) {
    UnitBoxHost& h = *static_cast<UnitBoxHost*>(host);
    if (h.tracker_.BudgetExhausted()) h.stopped_by_budget_ = true;
    if (h.tracker_.TimeExhausted()) h.stopped_by_time_ = true;
    return h.error_ || h.stopped_by_budget_ || h.stopped_by_time_ ? 1 : 0;
  }

 private:
  // 0 when `f` succeeded, 1 when it could not evaluate or threw (then, and once an error is
  // held, nothing more is evaluated).
  template <class F>
  int Guarded(F&& f) {
    if (error_) return 1;
    try {
      return f(*this) ? 0 : 1;
    } catch (...) {
      error_ = std::current_exception();
      return 1;
    }
  }
  const ProblemEvaluation& At(const double* x) {
    OutsideIpopt outside(lock_);
    return cache_.At(Eigen::Map<const Eigen::VectorXd>(x, n_));
  }
  const Eigen::MatrixXd* JacobianAt(const double* x) {
    OutsideIpopt outside(lock_);
    return cache_.JacobianAt(Eigen::Map<const Eigen::VectorXd>(x, n_));
  }

  EvaluationTracker& tracker_;
  PointCache cache_;
  std::unique_lock<std::mutex>& lock_;
  int n_;
  bool stopped_by_budget_ = false;
  bool stopped_by_time_ = false;
  std::exception_ptr error_;
};

// The plugin's entry point, loaded once per process and kept; base/plugin_loader.h says where
// it is looked for.
struct Plugin {
  HalfcarIpoptSolveFunction solve = nullptr;
  std::string error;  // why there is none
};

const Plugin& LoadedPlugin() {
  static const Plugin plugin = [] {
    const OpenedPlugin loaded = OpenPlugin("halfcar_ipopt.so", "the Ipopt plugin",
                                           "halfcar_ipopt_abi", HALFCAR_IPOPT_ABI,
                                           {"halfcar_ipopt_solve"});
    return Plugin{
        reinterpret_cast<HalfcarIpoptSolveFunction>(loaded.Symbol("halfcar_ipopt_solve")),
        loaded.error};
  }();
  if (plugin.solve == nullptr) throw InstallationError(plugin.error);
  return plugin;
}

}  // namespace

void RequireIpoptPlugin() { LoadedPlugin(); }

RunStatus RunIpopt(EvaluationTracker& tracker, GradientProvider& gradient,
                   const Eigen::VectorXd& start_unit, const OptimizerOptions& options) {
  const Plugin& plugin = LoadedPlugin();
  RunStatus status;
  std::unique_lock<std::mutex> lock(IpoptMutex());
  const int n = static_cast<int>(start_unit.size());
  UnitBoxHost host(tracker, gradient, lock, n);
  HalfcarIpoptRequest request{};
  request.variables = n;
  request.inequalities = tracker.inequality_count();
  request.start = start_unit.data();
  request.tolerance = options.relative_tolerance;
  request.acceptable_tolerance = 100 * options.relative_tolerance;
  request.constraint_tolerance = options.constraint_tolerance;
  request.print_level = options.verbose ? 3 : 0;
  request.host = &host;
  request.objective = &UnitBoxHost::Objective;
  request.objective_gradient = &UnitBoxHost::ObjectiveGradient;
  request.constraints = &UnitBoxHost::Constraints;
  request.constraint_jacobian = &UnitBoxHost::ConstraintJacobian;
  request.keep_going = &UnitBoxHost::KeepGoing;
  char name[64] = "", error[512] = "";
  const int code = plugin.solve(&request, name, sizeof name, error, sizeof error);
  if (host.error()) std::rethrow_exception(host.error());
  if (code == 1) {
    status.termination = "Invalid_Option";
    status.message = error;
    return status;
  }
  if (code != 0) {
    status.termination = "NonIpopt_Exception_Thrown";
    status.message = std::string("Ipopt: ") + error;
    return status;
  }
  status.termination = name;
  status.converged =
      status.termination == "Solve_Succeeded" || status.termination == "Solved_To_Acceptable_Level";
  if (!status.converged) {
    if (host.stopped_by_budget() || tracker.BudgetExhausted()) {
      status.termination = "Maximum_Evaluations_Exceeded";
      status.message = "evaluation budget spent before Ipopt converged";
    } else if (host.stopped_by_time()) {
      status.termination = "Maximum_WallTime_Exceeded";
      status.message = "time limit reached before Ipopt converged";
    } else {
      status.message = "Ipopt ended with " + status.termination;
    }
  }
  return status;
}

namespace {

class Ipopt final : public OptimizerBackend {
 public:
  std::string_view name() const override { return "ipopt"; }
  bool UsesGradient(const std::string&) const override { return true; }
  void Require() const override { RequireIpoptPlugin(); }
  RunStatus Run(EvaluationTracker& tracker, GradientProvider& gradient,
                const Eigen::VectorXd& start_unit, const OptimizerOptions& options,
                unsigned) const override {
    return RunIpopt(tracker, gradient, start_unit, options);
  }
};

}  // namespace

const OptimizerBackend& IpoptBackend() {
  static const Ipopt backend;
  return backend;
}

}  // namespace halfcar::internal
