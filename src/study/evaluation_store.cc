#include "study/evaluation_store.h"

#include <sqlite3.h>

#include <cstdint>
#include <cstring>
#include <filesystem>

#include "base/errors.h"
#include "base/version.h"

// xxHash compiled into this file (no library to link or load).
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace halfcar {

namespace {

// Statement with automatic finalization.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      throw InputError(file + ": evaluation store error: " + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

void Exec(sqlite3* db, const char* sql, const std::string& file) {
  char* error = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw InputError(file + ": evaluation store error: " + message);
  }
}

std::string Bytes(sqlite3_stmt* stmt, int column) {
  const void* data = sqlite3_column_blob(stmt, column);
  const int size = sqlite3_column_bytes(stmt, column);
  return data ? std::string(static_cast<const char*>(data), static_cast<size_t>(size)) : "";
}

// Records are keyed by program version and design: a store written by another version of
// halfcar (whose solver may give other numbers) is never reused, only recomputed.
std::string Key(std::string_view design) {
  std::string key(kVersion);
  key += '\n';
  key += design;
  return key;
}

// The layout this code writes (PRAGMA user_version): 2 added the checksum column, 3 made keys
// and outputs bytes.
constexpr int kSchemaVersion = 3;

// XXH3 over a record's fields: SQLite checks its pages' structure, not their content, so a
// flipped byte inside a stored number would otherwise come back as a wrong result.
std::int64_t Checksum(const std::string& key, const StoredEvaluation& e) {
  XXH3_state_t state;
  XXH3_64bits_reset(&state);
  const std::uint64_t sizes[3] = {key.size(), e.reason.size(), e.output.size()};
  XXH3_64bits_update(&state, sizes, sizeof sizes);
  XXH3_64bits_update(&state, key.data(), key.size());
  XXH3_64bits_update(&state, e.reason.data(), e.reason.size());
  XXH3_64bits_update(&state, e.output.data(), e.output.size());
  const unsigned char ok = e.ok ? 1 : 0;
  XXH3_64bits_update(&state, &ok, 1);
  XXH3_64bits_update(&state, &e.wall_time, sizeof e.wall_time);
  const std::uint64_t h = XXH3_64bits_digest(&state);
  std::int64_t signed_h;
  std::memcpy(&signed_h, &h, sizeof h);
  return signed_h;
}

int UserVersion(sqlite3* db, const std::string& file) {
  Statement s(db, "PRAGMA user_version", file);
  return sqlite3_step(s.get()) == SQLITE_ROW ? sqlite3_column_int(s.get(), 0) : 0;
}

// "" if the database's pages are sound; what is wrong otherwise.
std::string IntegrityProblem(sqlite3* db) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, "PRAGMA quick_check", -1, &stmt, nullptr) != SQLITE_OK) {
    return sqlite3_errmsg(db);
  }
  std::string problem;
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(stmt, 0);
    const std::string first = text ? reinterpret_cast<const char*>(text) : "";
    if (first != "ok") problem = first;
  } else {
    problem = sqlite3_errmsg(db);
  }
  sqlite3_finalize(stmt);
  return problem;
}

// The first of <file>.damaged, <file>.damaged.2, ... that does not exist.
std::filesystem::path SetAsideName(const std::string& file) {
  std::filesystem::path candidate = file + ".damaged";
  for (int i = 2; std::filesystem::exists(candidate); ++i) {
    candidate = file + ".damaged." + std::to_string(i);
  }
  return candidate;
}

}  // namespace

EvaluationStore::EvaluationStore(const std::string& file) : file_(file) {
  std::string problem = Open();
  if (problem.empty()) return;
  // A damaged store (truncated, overwritten, not a database) is moved aside with its journal
  // and a new one begun: its records are recomputed, none is trusted.
  namespace fs = std::filesystem;
  const fs::path aside = SetAsideName(file_);
  std::error_code ec;
  fs::rename(file_, aside, ec);
  if (ec) {
    throw InputError(file_ + ": the evaluation store is damaged (" + problem +
                     ") and cannot be moved aside (" + ec.message() + ")");
  }
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(file_ + suffix, ec);
  recovery_ = "the evaluation store was damaged (" + problem + "); set aside as " +
              aside.filename().string() + ", its evaluations are recomputed";
  if (problem = Open(); !problem.empty()) {
    throw InputError(file_ + ": cannot open the evaluation store: " + problem);
  }
}

std::string EvaluationStore::Open() {
  if (sqlite3_open_v2(file_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(file_ + ": cannot open the evaluation store: " + message);
  }
  const auto close = [&] {
    sqlite3_close(db_);
    db_ = nullptr;
  };
  sqlite3_busy_timeout(db_, 5000);
  // WAL: a killed writer never leaves a half-applied transaction; NORMAL synchronous is
  // durable against process death (not power loss), which is what resuming needs. A file
  // that is not a database fails here ("file is not a database").
  char* error = nullptr;
  if (sqlite3_exec(db_, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", nullptr, nullptr,
                   &error) != SQLITE_OK) {
    const int code = sqlite3_errcode(db_);
    const std::string message = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    close();
    if (code == SQLITE_NOTADB || code == SQLITE_CORRUPT) return message;
    throw InputError(file_ + ": cannot open the evaluation store: " + message);
  }
  if (std::string problem = IntegrityProblem(db_); !problem.empty()) {
    close();
    return problem;
  }
  try {
    // One write transaction, so that a process opening the store at the same time sees either
    // no table or the whole layout, never an unversioned one it would take for an old layout.
    // A sound store of this layout needs no write (a reader may open it while a run writes).
    if (UserVersion(db_, file_) == kSchemaVersion) return "";
    Exec(db_, "BEGIN IMMEDIATE", file_);
    if (UserVersion(db_, file_) != kSchemaVersion) {
      // A new file, or an older layout whose records carry no checksum: recomputed.
      Exec(db_, "DROP TABLE IF EXISTS evaluations", file_);
      Exec(db_,
           "CREATE TABLE evaluations ("
           " design BLOB PRIMARY KEY, ok INTEGER NOT NULL, reason TEXT NOT NULL,"
           " output BLOB NOT NULL, wall_time REAL NOT NULL, checksum INTEGER NOT NULL)",
           file_);
      Exec(db_, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(), file_);
    }
    Exec(db_, "COMMIT", file_);
  } catch (...) {
    close();
    throw;
  }
  return "";
}

EvaluationStore::~EvaluationStore() {
  try {
    Commit();
  } catch (const InputError&) {
    // Records that cannot be committed are not stored: a rerun computes them again.
  }
  sqlite3_finalize(find_);
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

sqlite3_stmt* EvaluationStore::PreparedLocked(sqlite3_stmt*& statement, const char* sql) const {
  if (!statement && sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &statement,
                                       nullptr) != SQLITE_OK) {
    statement = nullptr;
    throw InputError(file_ + ": evaluation store error: " + sqlite3_errmsg(db_));
  }
  return statement;
}

namespace {

// Leaves a kept statement ready for the next use, however this one ends (its bindings point
// into strings of the caller).
struct ResetOnExit {
  sqlite3_stmt* statement;
  ~ResetOnExit() {
    sqlite3_reset(statement);
    sqlite3_clear_bindings(statement);
  }
};

}  // namespace

std::optional<StoredEvaluation> EvaluationStore::Find(std::string_view design) const {
  std::lock_guard lock(mutex_);
  sqlite3_stmt* s = PreparedLocked(
      find_, "SELECT ok, reason, output, wall_time, checksum FROM evaluations WHERE design = ?");
  const ResetOnExit reset{s};
  const std::string key = Key(design);
  sqlite3_bind_blob(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) throw InputError(file_ + ": evaluation store error: " + sqlite3_errmsg(db_));
  StoredEvaluation e;
  e.ok = sqlite3_column_int(s, 0) != 0;
  e.reason = Bytes(s, 1);
  e.output = Bytes(s, 2);
  e.wall_time = sqlite3_column_double(s, 3);
  if (sqlite3_column_int64(s, 4) != Checksum(key, e)) {
    ++damaged_records_;  // recomputed, and overwritten when the new result is stored
    return std::nullopt;
  }
  return e;
}

void EvaluationStore::Put(std::string_view design, const StoredEvaluation& e) {
  std::lock_guard lock(mutex_);
  WriteLocked(design, e);
  CommitLocked();
}

void EvaluationStore::Buffer(std::string_view design, const StoredEvaluation& e) {
  std::lock_guard lock(mutex_);
  WriteLocked(design, e);
}

void EvaluationStore::Commit() {
  std::lock_guard lock(mutex_);
  CommitLocked();
}

void EvaluationStore::WriteLocked(std::string_view design, const StoredEvaluation& e) {
  if (!open_transaction_) {
    Exec(db_, "BEGIN", file_);
    open_transaction_ = true;
  }
  sqlite3_stmt* s = PreparedLocked(
      insert_,
      "INSERT OR REPLACE INTO evaluations (design, ok, reason, output, wall_time, checksum)"
      " VALUES (?, ?, ?, ?, ?, ?)");
  const ResetOnExit reset{s};
  const std::string key = Key(design);
  sqlite3_bind_blob(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  sqlite3_bind_int(s, 2, e.ok ? 1 : 0);
  sqlite3_bind_text(s, 3, e.reason.data(), static_cast<int>(e.reason.size()), SQLITE_STATIC);
  sqlite3_bind_blob(s, 4, e.output.data(), static_cast<int>(e.output.size()), SQLITE_STATIC);
  sqlite3_bind_double(s, 5, e.wall_time);
  sqlite3_bind_int64(s, 6, Checksum(key, e));
  if (sqlite3_step(s) != SQLITE_DONE) {
    throw InputError(file_ + ": cannot write the evaluation store: " + sqlite3_errmsg(db_));
  }
}

void EvaluationStore::CommitLocked() {
  if (!open_transaction_) return;
  // Cleared first: a failed COMMIT leaves SQLite to roll the transaction back.
  open_transaction_ = false;
  Exec(db_, "COMMIT", file_);
}

long long EvaluationStore::damaged_records() const {
  std::lock_guard lock(mutex_);
  return damaged_records_;
}

long long EvaluationStore::Count() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM evaluations", file_);
  if (sqlite3_step(s.get()) != SQLITE_ROW) return 0;
  return sqlite3_column_int64(s.get(), 0);
}

}  // namespace halfcar
