#pragma once
// The two kinds of failure a user can meet, and the exit codes the CLI gives them.
#include <stdexcept>
#include <string>

namespace halfcar {

// Bad input: malformed or out-of-range spec, missing file, bad CSV. The message is one line
// naming where (JSON path, file:line:column or CLI option), the value and what is allowed.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical method could not deliver: no stabilizing Riccati solution, unstable closed
// loop, fixed point not converged. The message says what failed and with which residual.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitInputError = 2;
inline constexpr int kExitSolverError = 3;

}  // namespace halfcar
