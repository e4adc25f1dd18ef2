#pragma once
// The C interface between halfcar and its Ipopt plugin (src/plugins/ipopt), the one part of
// halfcar that links Ipopt. Ipopt with MUMPS, METIS and SCOTCH cost about a quarter of every
// process's start-up; as a plugin it is loaded only by the first Ipopt run. The plugin knows
// nothing of halfcar's problems: it minimizes f(x) over the unit box subject to g(x) <= 0 and
// asks the host for the values and first derivatives (the Hessian is limited-memory BFGS).
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// Bumped whenever a struct or function below changes; the host refuses a plugin whose
// halfcar_ipopt_abi() differs from its own.
#define HALFCAR_IPOPT_ABI "halfcar-ipopt-abi-1"

typedef struct HalfcarIpoptRequest {
  int variables;       // n: x in the unit box [0, 1]^n
  int inequalities;    // m: g(x) <= 0
  const double* start; // n values in [0, 1]
  double tolerance;    // Ipopt's tol
  double acceptable_tolerance;
  double constraint_tolerance;  // constr_viol_tol
  int print_level;     // 0 silent
  void* host;
  // Each returns 0, or nonzero when the host cannot evaluate at x (Ipopt then cuts its step
  // back). The Jacobian is m x n, row-major.
  int (*objective)(void* host, const double* x, double* value);
  int (*objective_gradient)(void* host, const double* x, double* gradient);
  int (*constraints)(void* host, const double* x, double* values);
  int (*constraint_jacobian)(void* host, const double* x, double* jacobian);
  // After every iteration: 0 to go on, nonzero to stop (User_Requested_Stop).
  int (*keep_going)(void* host);
} HalfcarIpoptRequest;

// The plugin's interface version: HALFCAR_IPOPT_ABI as the plugin was built.
typedef const char* (*HalfcarIpoptAbiFunction)(void);

// Runs Ipopt from request->start. Returns 0 when Ipopt ran, with the name of its
// ApplicationReturnStatus ("Solve_Succeeded", ...) in `status`; 1 when Ipopt could not be
// initialized and 2 when it failed otherwise, with the message in `error`. Strings are
// truncated to their size - 1 bytes.
typedef int (*HalfcarIpoptSolveFunction)(const HalfcarIpoptRequest* request, char* status,
                                         size_t status_size, char* error, size_t error_size);

#ifdef __cplusplus
}
#endif
