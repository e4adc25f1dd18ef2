#include "fitting/loop_data.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "base/errors.h"

namespace halfcar {

namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

[[noreturn]] void FailAt(const std::string& source, size_t line, size_t column,
                         const std::string& value, const std::string& expected) {
  std::string where = source + ":" + std::to_string(line);
  if (column > 0) where += ":" + std::to_string(column);
  throw InputError(where + ": " + value + " is not allowed (expected " + expected + ")");
}

// A cell or header as the message shows it: cut at 40 characters, bytes outside printable
// ASCII as \xNN, so that a binary file still gives one readable line.
std::string Quote(const std::string& s) {
  std::string shown;
  for (unsigned char c : s.size() > 40 ? s.substr(0, 37) : s) {
    if (c >= 0x20 && c < 0x7f) {
      shown += static_cast<char>(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      shown += "\\x";
      shown += kHex[c >> 4];
      shown += kHex[c & 15];
    }
  }
  return "\"" + shown + (s.size() > 40 ? "..." : "") + "\"";
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, *value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

int CountDisplacementReversals(const std::vector<double>& displacement, double fraction) {
  if (displacement.size() < 2) return 0;
  const auto [lo, hi] = std::minmax_element(displacement.begin(), displacement.end());
  const double threshold = fraction * (*hi - *lo);
  if (!(threshold > 0.0)) return 0;
  int reversals = 0;
  int direction = 0;  // +1 rising, -1 falling, 0 not yet known
  double extreme = displacement.front();
  double start = displacement.front();
  for (double x : displacement) {
    if (direction == 0) {
      if (std::abs(x - start) >= threshold) {
        direction = x > start ? 1 : -1;
        extreme = x;
      }
    } else if (direction > 0) {
      if (x > extreme) extreme = x;
      else if (extreme - x >= threshold) { ++reversals; direction = -1; extreme = x; }
    } else {
      if (x < extreme) extreme = x;
      else if (x - extreme >= threshold) { ++reversals; direction = 1; extreme = x; }
    }
  }
  return reversals;
}

LoopData ParseLoopCsv(std::istream& in, const std::string& source, const LoopColumns& columns) {
  LoopData loop;
  loop.source = source;
  std::string line;
  size_t line_number = 0;
  std::vector<std::string> header;
  size_t header_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = SplitCells(t);
    header_line = line_number;
    break;
  }
  if (header.empty()) {
    FailAt(source, std::max<size_t>(line_number, 1), 0, "an empty file",
           "a header line naming the columns, then one sample per line");
  }
  // Column index of each quantity: time, displacement, force.
  const std::string* names[3] = {&columns.time, &columns.displacement, &columns.force};
  size_t index[3];
  for (int q = 0; q < 3; ++q) {
    auto it = std::find(header.begin(), header.end(), *names[q]);
    if (it == header.end()) {
      std::string list;
      for (size_t i = 0; i < header.size(); ++i) list += (i ? ", " : "") + Quote(header[i]);
      FailAt(source, header_line, 0, "a header without column " + Quote(*names[q]),
             "one of the header's columns: " + list);
    }
    index[q] = static_cast<size_t>(it - header.begin());
  }
  std::vector<double>* targets[3] = {&loop.time, &loop.displacement, &loop.force};
  size_t last_line = header_line;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (loop.size() == kMaxLoopSamples) {
      FailAt(source, line_number, 0, "more than " + std::to_string(kMaxLoopSamples) + " samples",
             "a loop of at most that many; decimate the recording");
    }
    const std::vector<std::string> cells = SplitCells(t);
    if (cells.size() != header.size()) {
      FailAt(source, line_number, std::min(cells.size(), header.size()) + 1,
             "a row of " + std::to_string(cells.size()) + " cells",
             std::to_string(header.size()) + " cells, as in the header");
    }
    for (int q = 0; q < 3; ++q) {
      double value = 0.0;
      const std::string& cell = cells[index[q]];
      if (!ParseDouble(cell, &value) || !std::isfinite(value)) {
        FailAt(source, line_number, index[q] + 1, Quote(cell),
               "a finite number in column " + Quote(*names[q]));
      }
      targets[q]->push_back(value);
    }
    const size_t n = loop.time.size();
    if (n >= 2 && !(loop.time[n - 1] > loop.time[n - 2])) {
      std::ostringstream v;
      v << loop.time[n - 1];
      std::ostringstream prev;
      prev << loop.time[n - 2];
      FailAt(source, line_number, index[0] + 1, v.str(),
             "time strictly increasing, > " + prev.str() + " of the previous sample");
    }
    last_line = line_number;
  }
  if (loop.size() < kMinLoopSamples ||
      CountDisplacementReversals(loop.displacement) < 2) {
    FailAt(source, last_line, index[1] + 1,
           std::to_string(loop.size()) + " samples with " +
               std::to_string(CountDisplacementReversals(loop.displacement)) +
               " displacement reversals",
           "at least one full loop: >= " + std::to_string(kMinLoopSamples) +
               " samples and >= 2 reversals of column " + Quote(columns.displacement));
  }
  return loop;
}

LoopData ReadLoopCsv(const std::string& file, const LoopColumns& columns) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open file (missing or unreadable)");
  return ParseLoopCsv(in, file, columns);
}

}  // namespace halfcar
