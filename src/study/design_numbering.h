#pragma once
// Numbers of the distinct designs of a run, 0, 1, ... in the order their keys are first seen:
// what tells a row's design from earlier rows' (the `source` column of evaluations.csv) in a
// run of any length. Each key is kept as a 128-bit digest (XXH3; two keys of one digest need
// about 2^64 designs) in a private temporary SQLite database, which holds up to its page
// cache (about 2 MB) in memory and the rest in a temporary file: a sweep's memory does not
// grow with its designs, which in memory would take about 60 B each.
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace halfcar {

class DesignNumbering {
 public:
  // Throws InputError if SQLite cannot open the temporary database.
  DesignNumbering();
  ~DesignNumbering();
  DesignNumbering(const DesignNumbering&) = delete;
  DesignNumbering& operator=(const DesignNumbering&) = delete;

  // The number of the design with this key (a new number for a key not seen before). Not
  // thread-safe. Throws InputError when the temporary file cannot be written (a full disk).
  long NumberOf(std::string_view key);
  long size() const { return size_; }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* find_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  long size_ = 0;
};

}  // namespace halfcar
