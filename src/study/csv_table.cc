#include "study/csv_table.h"

#include <charconv>
#include <cmath>

#include "io/json_reader.h"

namespace halfcar::study {

namespace {

std::string Field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

void AppendRow(std::string& out, const std::vector<std::string>& row) {
  for (size_t i = 0; i < row.size(); ++i) {
    if (i) out += ',';
    out += Field(row[i]);
  }
  out += '\n';
}

}  // namespace

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Inf" : "-Inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string CsvTable::ToText() const {
  std::string out;
  AppendRow(out, header);
  for (const auto& row : rows) AppendRow(out, row);
  return out;
}

void WriteCsv(const std::string& file, const CsvTable& table) {
  io::WriteFileAtomically(file, table.ToText());
}

}  // namespace halfcar::study
