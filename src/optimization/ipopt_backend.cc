#include "optimization/ipopt_backend.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <exception>
#include <mutex>
#include <string>

namespace halfcar::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

std::string StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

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

class UnitBoxNlp final : public Ipopt::TNLP {
 public:
  UnitBoxNlp(EvaluationTracker& tracker, GradientProvider& gradient,
             const Eigen::VectorXd& start_unit, std::unique_lock<std::mutex>& ipopt_lock)
      : tracker_(tracker), cache_(tracker, gradient), start_(start_unit), lock_(ipopt_lock) {}

  bool stopped_by_budget() const { return stopped_by_budget_; }
  bool stopped_by_time() const { return stopped_by_time_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(start_.size());
    m = tracker_.inequality_count();
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 0;
      x_u[i] = 1;
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = -2e19;  // below nlp_lower_bound_inf: no lower bound
      g_u[j] = 0;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*,
                          Index, bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const ProblemEvaluation& evaluation = At(n, x);
    if (!evaluation.ok) return false;
    obj_value = tracker_.ScaledObjective(evaluation);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const Eigen::MatrixXd* jacobian = JacobianAt(n, x);
    if (jacobian == nullptr) return false;
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = tracker_.ObjectiveGradient(*jacobian);
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const ProblemEvaluation& evaluation = At(n, x);
    if (!evaluation.ok) return false;
    Eigen::Map<Eigen::VectorXd>(g, m) = tracker_.ScaledInequalities(evaluation);
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (Index j = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i) {
          iRow[j * n + i] = j;
          jCol[j * n + i] = i;
        }
      }
      return true;
    }
    const Eigen::MatrixXd* jacobian = JacobianAt(n, x);
    if (jacobian == nullptr) return false;
    const Eigen::MatrixXd g = tracker_.InequalityJacobian(*jacobian);
    for (Index j = 0; j < m; ++j) {
      for (Index i = 0; i < n; ++i) values[j * n + i] = g(j, i);
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*,
              Index*, Number*) override {
    return false;  // limited-memory Hessian: never called
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (tracker_.BudgetExhausted()) stopped_by_budget_ = true;
    if (tracker_.TimeExhausted()) stopped_by_time_ = true;
    return !stopped_by_budget_ && !stopped_by_time_;
  }

 private:
  static Eigen::VectorXd Map(Index n, const Number* x) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  const ProblemEvaluation& At(Index n, const Number* x) {
    OutsideIpopt outside(lock_);
    return cache_.At(Map(n, x));
  }
  const Eigen::MatrixXd* JacobianAt(Index n, const Number* x) {
    OutsideIpopt outside(lock_);
    return cache_.JacobianAt(Map(n, x));
  }

  EvaluationTracker& tracker_;
  PointCache cache_;
  Eigen::VectorXd start_;
  bool stopped_by_budget_ = false;
  bool stopped_by_time_ = false;
  std::unique_lock<std::mutex>& lock_;
};

}  // namespace

RunStatus RunIpopt(EvaluationTracker& tracker, GradientProvider& gradient,
                   const Eigen::VectorXd& start_unit, const OptimizerOptions& options) {
  RunStatus status;
  std::unique_lock<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");  // no banner on stdout (results go there)
  app->Options()->SetIntegerValue("print_level", options.verbose ? 3 : 0);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("linear_solver", "mumps");
  app->Options()->SetNumericValue("tol", options.relative_tolerance);
  app->Options()->SetNumericValue("acceptable_tol", 100 * options.relative_tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  // The design must stay inside its box: evaluate exactly at bounds, never beyond.
  app->Options()->SetNumericValue("bound_relax_factor", 0);
  app->Options()->SetIntegerValue("max_iter", 100000);  // the evaluation budget stops it
  // An empty name: no ipopt.opt read from the working directory.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    status.termination = "Invalid_Option";
    status.message = "Ipopt could not be initialized";
    return status;
  }
  Ipopt::SmartPtr<UnitBoxNlp> nlp = new UnitBoxNlp(tracker, gradient, start_unit, lock);
  Ipopt::ApplicationReturnStatus code;
  try {
    code = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
  } catch (const std::exception& error) {
    status.termination = "NonIpopt_Exception_Thrown";
    status.message = std::string("Ipopt: ") + error.what();
    return status;
  }
  status.termination = StatusName(code);
  status.converged = code == Ipopt::Solve_Succeeded || code == Ipopt::Solved_To_Acceptable_Level;
  if (!status.converged) {
    if (nlp->stopped_by_budget() || tracker.BudgetExhausted()) {
      status.termination = "Maximum_Evaluations_Exceeded";
      status.message = "evaluation budget spent before Ipopt converged";
    } else if (nlp->stopped_by_time()) {
      status.termination = "Maximum_WallTime_Exceeded";
      status.message = "time limit reached before Ipopt converged";
    } else {
      status.message = "Ipopt ended with " + status.termination;
    }
  }
  return status;
}

}  // namespace halfcar::internal
