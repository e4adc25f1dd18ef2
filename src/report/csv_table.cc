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

CsvWriter::CsvWriter(const std::string& file, const std::vector<std::string>& header)
    : out_(file) {
  WriteRow(header);
}

void CsvWriter::WriteRow(const std::vector<std::string>& row) {
  line_.clear();
  AppendRow(line_, row);
  out_.Append(line_);
}

CsvView ParseCsvView(std::string_view text, const std::string& where) {
  CsvView view;
  std::vector<std::string_view> row;
  long line = 1;
  bool have_header = false;
  size_t i = 0;
  const size_t n = text.size();
  auto end_row = [&] {
    if (!have_header) {
      view.header = std::move(row);
      have_header = true;
    } else if (row.size() != view.header.size()) {
      throw InputError(where + ":" + std::to_string(line) + ": " + std::to_string(row.size()) +
                       " fields where the header has " + std::to_string(view.header.size()));
    } else {
      view.fields.insert(view.fields.end(), row.begin(), row.end());
      ++view.rows;
    }
    row.clear();
  };
  bool pending = false;  // a field has begun (a line that ends in a separator has one more)
  while (i < n) {
    std::string* quoted = nullptr;
    if (text[i] == '"') {
      const long opened = line;
      quoted = &view.unquoted.emplace_back();
      ++i;
      while (true) {
        if (i >= n) throw InputError(where + ":" + std::to_string(opened) + ": unterminated quote");
        if (text[i] == '"') {
          if (i + 1 < n && text[i + 1] == '"') {
            *quoted += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        *quoted += text[i++];
      }
    }
    // Unquoted run up to the next separator.
    const size_t stop = text.find_first_of(",\r\n", i);
    const size_t end = stop == std::string_view::npos ? n : stop;
    std::string_view field = text.substr(i, end - i);
    if (quoted) {
      quoted->append(field);
      field = *quoted;
    }
    i = end;
    if (i >= n) {
      // A last line without its line end.
      if (!field.empty() || quoted || !row.empty() || pending) {
        row.push_back(field);
        end_row();
      }
      pending = false;
      break;
    }
    row.push_back(field);
    if (text[i] == ',') {
      pending = true;
      ++i;
    } else {
      if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      ++i;
      end_row();
      pending = false;
      ++line;
    }
  }
  if (pending) {
    row.push_back(std::string_view());
    end_row();
  }
  return view;
}

CsvTable ParseCsv(std::string_view text, const std::string& where) {
  const CsvView view = ParseCsvView(text, where);
  CsvTable table;
  table.header.assign(view.header.begin(), view.header.end());
  table.rows.reserve(view.rows);
  const size_t columns = view.header.size();
  for (size_t r = 0; r < view.rows; ++r) {
    const auto first = view.fields.begin() + static_cast<std::ptrdiff_t>(r * columns);
    table.rows.emplace_back(first, first + static_cast<std::ptrdiff_t>(columns));
  }
  return table;
}

std::string ReadCsvText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return std::move(text).str();
}

CsvTable ReadCsv(const std::string& file) { return ParseCsv(ReadCsvText(file), file); }

}  // namespace halfcar
