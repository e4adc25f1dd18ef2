#include "base/number_rule.h"

#include <cmath>
#include <sstream>

#include "base/number_text.h"

namespace halfcar {

namespace {

// Whole bounds in full ("[2, 10000000]", "2147483647"), others in six digits.
std::string FormatBound(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

bool NumberRule::Admits(double x) const {
  if (!std::isfinite(x)) return false;
  if (integer && x != std::floor(x)) return false;
  if (lower_open ? !(x > lower) : !(x >= lower)) return false;
  if (upper_open ? !(x < upper) : !(x <= upper)) return false;
  return true;
}

std::string NumberRule::Describe() const {
  const std::string kind = integer ? "an integer" : "a finite number";
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (has_lower && has_upper) {
    return kind + " in " + (lower_open ? "(" : "[") + FormatBound(lower) + ", " +
           FormatBound(upper) + (upper_open ? ")" : "]");
  }
  if (has_lower) return kind + (lower_open ? " > " : " >= ") + FormatBound(lower);
  if (has_upper) return kind + (upper_open ? " < " : " <= ") + FormatBound(upper);
  return kind;
}

std::string NotAllowed(std::string_view name, std::string_view value, std::string_view what) {
  std::string s(name);
  s += ": ";
  s += value;
  s += " is not allowed (expected ";
  s += what;
  s += ")";
  return s;
}

bool CheckSetting(std::string_view name, double value, const NumberRule& rule, std::string* why) {
  if (rule.Admits(value)) return true;
  return Invalid(why, NotAllowed(name, FormatNumber(value), rule.Describe()));
}

bool Invalid(std::string* why, std::string message) {
  if (why != nullptr) *why = std::move(message);
  return false;
}

}  // namespace halfcar
