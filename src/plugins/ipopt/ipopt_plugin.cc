// The Ipopt plugin: Ipopt's interior-point method behind the C interface of
// optimization/ipopt_plugin_abi.h. Built as a loadable module (halfcar_ipopt.so) that only
// optimization/ipopt_backend.cc opens, on the first Ipopt run.
#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "optimization/ipopt_plugin_abi.h"

namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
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

void Copy(const std::string& text, char* out, size_t size) {
  if (out == nullptr || size == 0) return;
  const size_t n = std::min(text.size(), size - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

// The request as Ipopt's TNLP: the unit box, g(x) <= 0 with no lower bound, a dense Jacobian.
class UnitBoxNlp final : public Ipopt::TNLP {
 public:
  explicit UnitBoxNlp(const HalfcarIpoptRequest& request) : r_(request) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = r_.variables;
    m = r_.inequalities;
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::fill(x_l, x_l + n, 0.0);
    std::fill(x_u, x_u + n, 1.0);
    std::fill(g_l, g_l + m, -2e19);  // below nlp_lower_bound_inf: no lower bound
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*,
                          Index, bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::copy(r_.start, r_.start + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& value) override {
    return r_.objective(r_.host, x, &value) == 0;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* gradient) override {
    return r_.objective_gradient(r_.host, x, gradient) == 0;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return r_.constraints(r_.host, x, g) == 0;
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
    return r_.constraint_jacobian(r_.host, x, values) == 0;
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
    return r_.keep_going(r_.host) == 0;
  }

 private:
  const HalfcarIpoptRequest& r_;
};

}  // namespace

extern "C" __attribute__((visibility("default"))) const char* halfcar_ipopt_abi(void) {
  return HALFCAR_IPOPT_ABI;
}

extern "C" __attribute__((visibility("default"))) int halfcar_ipopt_solve(
    const HalfcarIpoptRequest* request, char* status, size_t status_size, char* error,
    size_t error_size) {
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetStringValue("sb", "yes");  // no banner on stdout (results go there)
    app->Options()->SetIntegerValue("print_level", request->print_level);
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetStringValue("linear_solver", "mumps");
    app->Options()->SetNumericValue("tol", request->tolerance);
    app->Options()->SetNumericValue("acceptable_tol", request->acceptable_tolerance);
    app->Options()->SetNumericValue("constr_viol_tol", request->constraint_tolerance);
    // The design must stay inside its box: evaluate exactly at bounds, never beyond.
    app->Options()->SetNumericValue("bound_relax_factor", 0);
    app->Options()->SetIntegerValue("max_iter", 100000);  // the host's budget stops it
    // An empty name: no ipopt.opt read from the working directory.
    if (app->Initialize("") != Ipopt::Solve_Succeeded) {
      Copy("Ipopt could not be initialized", error, error_size);
      return 1;
    }
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = new UnitBoxNlp(*request);
    Copy(StatusName(app->OptimizeTNLP(nlp)), status, status_size);
    return 0;
  } catch (const std::exception& e) {
    Copy(e.what(), error, error_size);
  } catch (...) {
    Copy("unknown exception", error, error_size);
  }
  return 2;
}
