#pragma once
// The kinds of failure a user can meet, and the exit codes the CLI gives them.
#include <stdexcept>
#include <string>

namespace halfcar {

// `text` on one line: control characters (a newline in a JSON key or a file name, say) as
// \n, \r, \t or \xNN, so that every message stays the one line the CLI promises.
inline std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

// Bad input: malformed or out-of-range spec, missing file, bad CSV. The message is one line
// naming where (JSON path, file:line:column or CLI option), the value and what is allowed.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(OneLine(what)) {}
  explicit InputError(const char* what) : InputError(std::string(what)) {}

  // "<pointer>: <rest>" about the value at a JSON Pointer of the spec ("" the document
  // itself, written "/"), which pointer() then returns.
  static InputError AtPointer(const std::string& pointer, const std::string& rest) {
    InputError e((pointer.empty() ? std::string("/") : pointer) + ": " + rest);
    e.pointer_ = pointer;
    e.has_pointer_ = true;
    return e;
  }
  // Whether the message is about a value of the spec, and its JSON Pointer; messages that
  // start with a file name (file:line:column, a from_fit result) or a CLI option have none.
  bool has_pointer() const { return has_pointer_; }
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
  bool has_pointer_ = false;
};

// halfcar itself is incomplete: a plugin missing or from another version. The message names
// what is missing, where it was looked for, and the remedy.
class InstallationError : public std::runtime_error {
 public:
  explicit InstallationError(const std::string& what) : std::runtime_error(OneLine(what)) {}
};

// A numerical method could not deliver: no stabilizing Riccati solution, unstable closed
// loop, fixed point not converged. The message says what failed and with which residual.
// Why: the iteration limit, a physical obstruction (no Gaussian equivalent exists), no
// stabilizing controller, or a numerical method that broke down.
enum class SolverFailure {
  kNumerical,       // a factorization, decomposition or reordering failed
  kNotConverged,    // an iteration limit was reached
  kSaturated,       // the hysteretic displacement saturates: no equivalent-linear fixed point
  kNoController,    // the Riccati equation has no stabilizing solution
  kUnstable,        // the closed loop is unstable
};

inline const char* ToString(SolverFailure reason) {
  switch (reason) {
    case SolverFailure::kNumerical: return "numerical";
    case SolverFailure::kNotConverged: return "not_converged";
    case SolverFailure::kSaturated: return "saturated";
    case SolverFailure::kNoController: return "no_controller";
    case SolverFailure::kUnstable: return "unstable";
  }
  return "?";
}

class SolverError : public std::runtime_error {
 public:
  explicit SolverError(const std::string& what, SolverFailure reason = SolverFailure::kNumerical)
      : std::runtime_error(OneLine(what)), reason_(reason) {}
  SolverFailure reason() const { return reason_; }

 private:
  SolverFailure reason_;
};

inline constexpr int kExitInputError = 2;
inline constexpr int kExitSolverError = 3;
inline constexpr int kExitInstallationError = 4;
// A study that ran to its end without a design meeting its constraints: its files are all
// written, its best design is the least infeasible one and says so.
inline constexpr int kExitInfeasible = 5;

}  // namespace halfcar
