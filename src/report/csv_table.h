#pragma once
// Comma-separated tables for study outputs: a header row, then rows of fields; numbers in
// the shortest text that reads back to the same double, NaN for a missing number, fields
// with commas or quotes quoted (RFC 4180).
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "base/atomic_file.h"
#include "base/number_text.h"

namespace halfcar {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  void AddRow(std::vector<std::string> row) { rows.push_back(std::move(row)); }
  std::string ToText() const;
};

// Written atomically (no half-written file after a crash).
void WriteCsv(const std::string& file, const CsvTable& table);

// The same file row by row, for tables too long to hold as text (a study's evaluations):
// the header now, each row as it comes, nothing at `file` until Commit.
class CsvWriter {
 public:
  CsvWriter(const std::string& file, const std::vector<std::string>& header);
  void WriteRow(const std::vector<std::string>& row);
  void Commit() { out_.Commit(); }

 private:
  AtomicFileWriter out_;
  std::string line_;
};

// A CSV text split in place, for reading large tables without a string per field: the
// fields are views of the text, or of `unquoted` for quoted fields. Valid while the text and
// the view live (moving the view keeps them valid).
struct CsvView {
  std::vector<std::string_view> header;
  std::vector<std::string_view> fields;  // the rows after the header, row-major
  size_t rows = 0;
  std::deque<std::string> unquoted;

  std::string_view at(size_t row, size_t column) const {
    return fields[row * header.size() + column];
  }
};

// Parses CSV text as ToText writes it (RFC 4180 quoting, "\n" or "\r\n" line ends): the first
// row is the header. Throws InputError("<where>:<line>: ...") for an unterminated quote or a
// row whose field count differs from the header's.
CsvTable ParseCsv(std::string_view text, const std::string& where);
CsvView ParseCsvView(std::string_view text, const std::string& where);
// Reads a CSV file; a missing file is an InputError naming it.
CsvTable ReadCsv(const std::string& file);
// The text of a CSV file for ParseCsvView; a missing file is an InputError naming it.
std::string ReadCsvText(const std::string& file);

}  // namespace halfcar
