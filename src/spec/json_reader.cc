#include "spec/json_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace halfcar {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string TypeName(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  return "null";
}

// An integral double as int, clamped into int's range (a cast of an out-of-range value is
// undefined), so that an Options::IsValid sees a huge value as an out-of-range one.
int ClampToInt(double x) {
  return static_cast<int>(std::clamp(x, double(std::numeric_limits<int>::min()),
                                     double(std::numeric_limits<int>::max())));
}

// Edit distance (insertions, deletions, substitutions, transpositions of neighbours),
// case-insensitive: how far a typo is from the key meant.
size_t TypoDistance(std::string_view a, std::string_view b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = j;
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

// A typo of `key`: at most 2 edits, and fewer than half its length.
bool LooksLikeTypoOf(std::string_view typo, std::string_view key) {
  const size_t d = TypoDistance(typo, key);
  return d > 0 && d <= 2 && 2 * d < key.size();
}

}  // namespace

std::string PointerToken(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string Render(const nlohmann::json& value) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    const double x = value.get<double>();
    return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  }
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

void Fail(const std::string& path, const nlohmann::json& value, const std::string& expected) {
  throw AtPath(path, Render(value) + " is not allowed (expected " + expected + ")");
}

InputError AtPath(const std::string& path, const std::string& rest) {
  // Paths inside another file ("fit.json#/bouc_wen") are no pointers into the spec.
  if (path.empty() || path.front() == '/') return InputError::AtPointer(path, rest);
  return InputError(path + ": " + rest);
}

double CheckNumber(const nlohmann::json& value, const std::string& path, const NumberRule& rule) {
  if (!value.is_number()) Fail(path, value, rule.Describe() + ", found " + TypeName(value));
  const double x = value.get<double>();
  if (!rule.Admits(x)) Fail(path, value, rule.Describe());
  // An integer literal beyond 2^53 has no exact double: 2^53 + 1 would be read as 2^53 and
  // two seeds would silently give the same run.
  constexpr std::uint64_t kExact = std::uint64_t{1} << 53;
  const bool inexact =
      value.is_number_unsigned()  ? value.get<std::uint64_t>() > kExact
      : value.is_number_integer() ? std::abs(value.get<std::int64_t>()) > std::int64_t(kExact)
                                  : false;
  if (inexact) {
    Fail(path, value,
         rule.Describe() + "; integers beyond 2^53 = 9007199254740992 are not exactly "
                           "representable");
  }
  return x;
}

ObjectReader::ObjectReader(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) Fail(path_, object_, "an object, found " + TypeName(object_));
}

bool ObjectReader::Has(std::string_view key) const {
  asked_.emplace(key);
  return object_.contains(key);
}

const nlohmann::json* ObjectReader::Find(std::string_view key) {
  asked_.emplace(key);
  auto it = object_.find(key);
  if (it == object_.end()) return nullptr;
  consumed_.emplace(key);
  return &*it;
}

const nlohmann::json& ObjectReader::Require(std::string_view key) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) {
    const std::string where = path_.empty() ? std::string("the document") : path_;
    // A misspelt key is what the user has to fix: name it, not the key it failed to be.
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (!consumed_.contains(it.key()) && LooksLikeTypoOf(it.key(), key)) {
        throw AtPath(PathOf(it.key()), "unknown key (did you mean \"" + std::string(key) +
                                           "\"? it is required in " + where + ")");
      }
    }
    throw AtPath(PathOf(key), "missing (required in " + where + ")");
  }
  return *v;
}

const nlohmann::json& ObjectReader::Value(std::string_view key) { return Require(key); }

double ObjectReader::Number(std::string_view key, const NumberRule& rule) {
  return CheckNumber(Require(key), PathOf(key), rule);
}

double ObjectReader::NumberOr(std::string_view key, double fallback, const NumberRule& rule) {
  const nlohmann::json* v = Find(key);
  return v == nullptr ? fallback : CheckNumber(*v, PathOf(key), rule);
}

int ObjectReader::Integer(std::string_view key, const NumberRule& rule) {
  NumberRule r = rule;
  r.integer = true;
  return ClampToInt(CheckNumber(Require(key), PathOf(key), r));
}

int ObjectReader::IntegerOr(std::string_view key, int fallback, const NumberRule& rule) {
  if (!Has(key)) return fallback;
  return Integer(key, rule);
}

double ObjectReader::NumberOr(std::string_view key, double fallback) {
  return NumberOr(key, fallback, NumberRule::Any());
}

int ObjectReader::IntegerOr(std::string_view key, int fallback) {
  if (!Has(key)) return fallback;
  return Integer(key, NumberRule::Count(std::numeric_limits<int>::min(),
                                        std::numeric_limits<int>::max()));
}

bool ObjectReader::Boolean(std::string_view key) {
  const nlohmann::json& v = Require(key);
  if (!v.is_boolean()) Fail(PathOf(key), v, "true or false, found " + TypeName(v));
  return v.get<bool>();
}

bool ObjectReader::BooleanOr(std::string_view key, bool fallback) {
  return Has(key) ? Boolean(key) : fallback;
}

std::string ObjectReader::String(std::string_view key) {
  const nlohmann::json& v = Require(key);
  if (!v.is_string()) Fail(PathOf(key), v, "a string, found " + TypeName(v));
  return v.get<std::string>();
}

std::string ObjectReader::StringOr(std::string_view key, std::string fallback) {
  return Has(key) ? String(key) : fallback;
}

std::string ObjectReader::Choice(std::string_view key, const std::vector<std::string>& allowed) {
  const std::string value = String(key);
  for (const auto& a : allowed) {
    if (a == value) return value;
  }
  std::string list;
  for (size_t i = 0; i < allowed.size(); ++i) {
    list += (i ? ", " : "") + std::string("\"") + allowed[i] + "\"";
  }
  Fail(PathOf(key), value, "one of " + list);
}

std::string ObjectReader::ChoiceOr(std::string_view key, std::string fallback,
                                   const std::vector<std::string>& allowed) {
  return Has(key) ? Choice(key, allowed) : fallback;
}

ObjectReader ObjectReader::Object(std::string_view key) {
  return ObjectReader(Require(key), PathOf(key));
}

void ObjectReader::Finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (consumed_.contains(it.key())) continue;
    // The keys this object was asked for include the optional ones it lacks.
    for (const std::string& known : asked_) {
      if (!object_.contains(known) && LooksLikeTypoOf(it.key(), known)) {
        throw AtPath(PathOf(it.key()), "unknown key (did you mean \"" + known + "\"?)");
      }
    }
    throw AtPath(PathOf(it.key()), "unknown key (not part of the spec; check spelling)");
  }
}

void ObjectReader::Reject(const std::string& why) const {
  const size_t colon = why.find(": ");
  if (colon == std::string::npos) throw AtPath(path_, why);
  const std::string key = why.substr(0, colon);
  std::string rest = why.substr(colon + 2);
  std::string path = path_;
  const nlohmann::json* value = &object_;
  size_t start = 0;
  while (start <= key.size()) {
    const size_t slash = std::min(key.find('/', start), key.size());
    const std::string token = key.substr(start, slash - start);
    path.append("/").append(PointerToken(token));
    const bool index = !token.empty() && token.size() < 10 &&
                       token.find_first_not_of("0123456789") == std::string::npos;
    if (value != nullptr && value->is_object() && value->contains(token)) {
      value = &value->at(token);
    } else if (value != nullptr && value->is_array() && index && std::stoul(token) < value->size()) {
      value = &value->at(std::stoul(token));
    } else {
      value = nullptr;
    }
    start = slash + 1;
  }
  const std::string marker = " is not allowed";
  const size_t end = rest.find(marker);
  if (value != nullptr && end != std::string::npos) rest = Render(*value) + rest.substr(end);
  throw AtPath(path, rest);
}

namespace {

// Deeper than any spec needs (a study nests about 6 levels); the limit keeps recursive walks
// over the document (file references, rendering) far from the stack's end.
constexpr int kMaxJsonDepth = 64;

// A spec, even one listing a 10^6-point sweep, is a few tens of MiB.
constexpr size_t kMaxJsonFileBytes = size_t{256} << 20;

// nlohmann's message after its "[json.exception.…] " prefix.
std::string WithoutPrefix(const std::string& what) {
  const auto pos = what.find("] ");
  return pos == std::string::npos ? what : what.substr(pos + 2);
}

// "line L, column C" of byte `offset` in `text`, counted as nlohmann counts them (1-based).
std::string LineColumn(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, column = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// A SAX pass that only records where the parser gave up. The DOM parser's out-of-range error
// (a number beyond the double range) carries no position; the SAX event does.
class ErrorPosition final : public nlohmann::json_sax<nlohmann::json> {
 public:
  size_t offset = 0;
  std::string token;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception&) override {
    offset = position;
    token = last_token;
    return false;
  }
};

}  // namespace

nlohmann::json ParseJsonText(std::string_view text, const std::string& source) {
  const auto depth_limit = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth >= kMaxJsonDepth) {  // `depth` counts the containers around this event
      throw InputError(source + ": malformed JSON: nested deeper than " +
                       std::to_string(kMaxJsonDepth) + " levels (a spec needs fewer than 10)");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, depth_limit);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's text already reads "parse error at line 3, column 5: ...".
    throw InputError(source + ": malformed JSON: " + WithoutPrefix(e.what()));
  } catch (const nlohmann::json::out_of_range& e) {
    // out_of_range.406: a number such as 1e999 that no double holds.
    ErrorPosition where;
    nlohmann::json::sax_parse(text, &where);
    const size_t start = where.offset >= where.token.size() ? where.offset - where.token.size() : 0;
    throw InputError(source + ": malformed JSON: " + WithoutPrefix(e.what()) + " at " +
                     LineColumn(text, start) + " (numbers must be finite doubles)");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed JSON: " + WithoutPrefix(e.what()));
  }
}

nlohmann::json ReadJsonFile(const std::string& file) {
  return ParseJsonText(ReadSpecFileText(file), file);
}

std::string ReadSpecFileText(const std::string& file) {
  // A directory opens as a stream but fails on the first read.
  std::error_code ignored;
  if (std::filesystem::is_directory(file, ignored)) {
    throw InputError(file + ": cannot open file (a directory, not a JSON file)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open file (missing or unreadable)");
  // Read in blocks up to a cap, so that a device or a runaway pipe cannot exhaust memory.
  std::string text;
  char block[65536];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    text.append(block, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxJsonFileBytes) {
      throw InputError(file + ": too large for a spec (more than " +
                       std::to_string(kMaxJsonFileBytes >> 20) + " MiB)");
    }
  }
  if (in.bad()) throw InputError(file + ": cannot read file");
  return text;
}

std::string ResolveSpecPath(const std::string& name, const std::string& base_dir) {
  const std::filesystem::path given(name);
  if (given.is_absolute() || base_dir.empty()) return name;
  return (std::filesystem::path(base_dir) / given).string();
}

bool IsRegularFile(const std::string& path) {
  // The system calls would read a name only up to a NUL and so find another file.
  if (path.find('\0') != std::string::npos) return false;
  std::error_code ignored;
  return std::filesystem::is_regular_file(path, ignored);
}

}  // namespace halfcar
