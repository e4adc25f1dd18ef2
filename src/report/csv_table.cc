#include "report/csv_table.h"


#include "base/atomic_file.h"

namespace halfcar {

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

std::string CsvTable::ToText() const {
  std::string out;
  AppendRow(out, header);
  for (const auto& row : rows) AppendRow(out, row);
  return out;
}

void WriteCsv(const std::string& file, const CsvTable& table) {
  WriteFileAtomically(file, table.ToText());
}

}  // namespace halfcar
