#pragma once
// Allowed range of a numeric setting, and the one-line message that names a violation. Used
// by every Options::IsValid and by the JSON readers, so that a range is stated once and the
// message reads the same from the library and from a spec:
//   anderson_mixing: 1.5 is not allowed (expected a finite number in (0, 1])
#include <limits>
#include <string>
#include <string_view>

namespace halfcar {

struct NumberRule {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  bool integer = false;

  static NumberRule Any() { return {}; }
  static NumberRule Positive() { return {0.0, kInf, true, false}; }
  static NumberRule NonNegative() { return {0.0, kInf, false, false}; }
  static NumberRule Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static NumberRule AtLeast(double lo) { return {lo, kInf, false, false}; }
  static NumberRule Count(double lo, double hi = kInf) { return {lo, hi, false, false, true}; }

  bool Admits(double x) const;
  std::string Describe() const;  // "a finite number > 0", "an integer in [1, 64]"

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

// "<name>: <value> is not allowed (expected <what>)".
std::string NotAllowed(std::string_view name, std::string_view value, std::string_view what);

// For Options::IsValid: true if `rule` admits `value`; otherwise writes the NotAllowed message
// for `name` into *why (if why is not null) and returns false.
bool CheckSetting(std::string_view name, double value, const NumberRule& rule, std::string* why);

// Sets *why (if not null) to `message` and returns false: the tail of an IsValid check.
bool Invalid(std::string* why, std::string message);

}  // namespace halfcar
