#include "study/design_numbering.h"

#include <sqlite3.h>

#include <cstdint>
#include <cstring>
#include <string>

// xxHash compiled into this file (no library to link or load): only its 128-bit XXH3.
#define XXH_INLINE_ALL
#include <xxhash.h>

#include "base/errors.h"

namespace halfcar {

namespace {

[[noreturn]] void Fail(sqlite3* db, const char* what) {
  throw InputError(std::string("temporary design index (SQLite, in $SQLITE_TMPDIR, $TMPDIR or /var/tmp): ") + what +
                   ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

std::int64_t Signed(std::uint64_t v) {
  std::int64_t s;
  std::memcpy(&s, &v, sizeof v);
  return s;
}

}  // namespace

DesignNumbering::DesignNumbering() {
  // "": a private database on disk, created only when its pages overflow the cache, and
  // deleted when closed (with SQLite built as by default and by Debian, SQLITE_TEMP_STORE=1;
  // a build with 3 keeps it in memory whatever is asked). No journal: nothing in it must
  // survive the process.
  if (sqlite3_open_v2("", &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("temporary design index (SQLite): cannot be opened: " + message);
  }
  const char* setup =
      "PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; "
      "CREATE TABLE designs(low INTEGER, high INTEGER, number INTEGER, PRIMARY KEY(low, high)) "
      "WITHOUT ROWID;";
  if (sqlite3_exec(db_, setup, nullptr, nullptr, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_, "SELECT number FROM designs WHERE low = ?1 AND high = ?2", -1,
                         &find_, nullptr) != SQLITE_OK ||
      sqlite3_prepare_v2(db_, "INSERT INTO designs VALUES (?1, ?2, ?3)", -1, &insert_,
                         nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_finalize(find_);
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
    throw InputError("temporary design index (SQLite): cannot be set up: " + message);
  }
}

DesignNumbering::~DesignNumbering() {
  sqlite3_finalize(find_);
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

long DesignNumbering::NumberOf(std::string_view key) {
  const XXH128_hash_t h = XXH3_128bits(key.data(), key.size());
  sqlite3_bind_int64(find_, 1, Signed(h.low64));
  sqlite3_bind_int64(find_, 2, Signed(h.high64));
  const int found = sqlite3_step(find_);
  const long number = found == SQLITE_ROW ? static_cast<long>(sqlite3_column_int64(find_, 0)) : -1;
  sqlite3_reset(find_);
  if (found != SQLITE_ROW && found != SQLITE_DONE) Fail(db_, "lookup failed");
  if (number >= 0) return number;
  sqlite3_bind_int64(insert_, 1, Signed(h.low64));
  sqlite3_bind_int64(insert_, 2, Signed(h.high64));
  sqlite3_bind_int64(insert_, 3, size_);
  const int inserted = sqlite3_step(insert_);
  sqlite3_reset(insert_);
  if (inserted != SQLITE_DONE) Fail(db_, "cannot be written");
  return size_++;
}

}  // namespace halfcar
