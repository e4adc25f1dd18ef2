#include "report/csv_table.h"

#include <fstream>
#include <sstream>

#include "base/atomic_file.h"
#include "base/errors.h"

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

CsvTable ParseCsv(std::string_view text, const std::string& where) {
  CsvTable table;
  std::vector<std::string> row;
  std::string field;
  long line = 1;
  size_t i = 0;
  const size_t n = text.size();
  auto end_row = [&] {
    row.push_back(std::move(field));
    field.clear();
    if (table.header.empty() && table.rows.empty()) {
      table.header = std::move(row);
    } else if (row.size() != table.header.size()) {
      throw InputError(where + ":" + std::to_string(line) + ": " + std::to_string(row.size()) +
                       " fields where the header has " + std::to_string(table.header.size()));
    } else {
      table.rows.push_back(std::move(row));
    }
    row.clear();
  };
  while (i < n) {
    if (text[i] == '"') {
      const long opened = line;
      ++i;
      while (true) {
        if (i >= n) throw InputError(where + ":" + std::to_string(opened) + ": unterminated quote");
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        field += text[i++];
      }
    }
    // Unquoted run up to the next separator.
    const size_t stop = text.find_first_of(",\r\n", i);
    const size_t end = stop == std::string_view::npos ? n : stop;
    field.append(text.substr(i, end - i));
    i = end;
    if (i >= n) break;
    if (text[i] == ',') {
      row.push_back(std::move(field));
      field.clear();
      ++i;
    } else {
      if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      ++i;
      end_row();
      ++line;
    }
  }
  // A last line without its line end.
  if (!field.empty() || !row.empty()) end_row();
  return table;
}

CsvTable ReadCsv(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsv(text.str(), file);
}

}  // namespace halfcar
