#pragma once
// Path-aware reading and validation of JSON specs. Every accessor checks type and range and
// throws InputError with the JSON Pointer of the offending value, the value and the rule:
//   /vehicle/front/damping: -5 is not allowed (expected a number >= 0)
// Finish() rejects keys nobody asked for, so typos never become silent defaults.
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "base/number_rule.h"

namespace halfcar {

// JSON Pointer escaping of one reference token (RFC 6901).
std::string PointerToken(std::string_view key);
// Short rendering of a JSON value for an error message (long values are cut).
std::string Render(const nlohmann::json& value);
// Throws InputError("<path>: <value> is not allowed (expected <what>)").
[[noreturn]] void Fail(const std::string& path, const nlohmann::json& value,
                       const std::string& expected);
// InputError("<path>: <rest>"), carrying the path as its pointer() when it is a JSON Pointer
// into the spec ("" the document), not a place in another file.
InputError AtPath(const std::string& path, const std::string& rest);

// Reads one JSON object, remembering which keys were consumed.
class ObjectReader {
 public:
  // `path` is the JSON Pointer of `object` ("" for the document root).
  ObjectReader(const nlohmann::json& object, std::string path);

  const std::string& path() const { return path_; }
  std::string PathOf(std::string_view key) const { return path_ + "/" + PointerToken(key); }
  bool Has(std::string_view key) const;

  double Number(std::string_view key, const NumberRule& rule);
  double NumberOr(std::string_view key, double fallback, const NumberRule& rule);
  int Integer(std::string_view key, const NumberRule& rule);
  int IntegerOr(std::string_view key, int fallback, const NumberRule& rule);
  // Type-only reads for settings whose ranges an Options::IsValid checks: any finite number,
  // any integer that fits an int.
  double NumberOr(std::string_view key, double fallback);
  int IntegerOr(std::string_view key, int fallback);
  bool Boolean(std::string_view key);
  bool BooleanOr(std::string_view key, bool fallback);
  std::string String(std::string_view key);
  std::string StringOr(std::string_view key, std::string fallback);
  // A string that must be one of `allowed`.
  std::string Choice(std::string_view key, const std::vector<std::string>& allowed);
  std::string ChoiceOr(std::string_view key, std::string fallback,
                       const std::vector<std::string>& allowed);
  ObjectReader Object(std::string_view key);
  // The raw value (marks the key as consumed); throws if missing.
  const nlohmann::json& Value(std::string_view key);
  const nlohmann::json* Find(std::string_view key);

  // Throws for the first key that was never read.
  void Finish() const;

  // Throws the InputError for an Options::IsValid message "<key>: <value> is not allowed
  // (...)" about this object: <key> (a key, or a relative pointer "bounds/n") becomes its JSON
  // path, and <value> the value as the spec wrote it, when the spec has it.
  [[noreturn]] void Reject(const std::string& why) const;

 private:
  const nlohmann::json& Require(std::string_view key);
  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string, std::less<>> consumed_;
  // Every key asked for (Has, Find, ...), present or not: the candidates a misspelt key is
  // matched against.
  mutable std::set<std::string, std::less<>> asked_;
};

// Checks a JSON value as a number under `rule` (not NaN, not Inf, in range).
double CheckNumber(const nlohmann::json& value, const std::string& path, const NumberRule& rule);

// Parses JSON text; a syntax error, a number beyond the double range or nesting deeper than 64
// levels is an InputError that names `source` and, where the parser knows it, the line and
// column.
nlohmann::json ParseJsonText(std::string_view text, const std::string& source);

// Reads and parses a file; a missing or unreadable file, or one beyond 256 MiB, is an
// InputError naming it.
nlohmann::json ReadJsonFile(const std::string& file);
// The bytes of such a file, with the same errors.
std::string ReadSpecFileText(const std::string& file);

// A file named in a spec: absolute as written, else relative to `base_dir` (the spec file's
// directory; "" for the current directory).
std::string ResolveSpecPath(const std::string& name, const std::string& base_dir);

// Whether `path` names an existing regular file. Never throws: a name the file system rejects
// (too long, a NUL byte) is simply not a file.
bool IsRegularFile(const std::string& path);

}  // namespace halfcar
