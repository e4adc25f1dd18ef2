#include "study/evaluation_store.h"

#include <sqlite3.h>

#include "base/errors.h"
#include "base/version.h"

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

std::string Text(sqlite3_stmt* stmt, int column) {
  const unsigned char* text = sqlite3_column_text(stmt, column);
  return text ? reinterpret_cast<const char*>(text) : "";
}

// Records are keyed by program version and design: a store written by another version of
// halfcar (whose solver may give other numbers) is never reused, only recomputed.
std::string Key(const std::string& design) { return std::string(kVersion) + "\n" + design; }

}  // namespace

EvaluationStore::EvaluationStore(const std::string& file) : file_(file) {
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(file + ": cannot open the evaluation store: " + message);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    // WAL: a killed writer never leaves a half-applied transaction; NORMAL synchronous is
    // durable against process death (not power loss), which is what resuming needs.
    Exec(db_, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", file_);
    Exec(db_,
         "CREATE TABLE IF NOT EXISTS evaluations ("
         " design TEXT PRIMARY KEY, ok INTEGER NOT NULL, reason TEXT NOT NULL,"
         " output TEXT NOT NULL, wall_time REAL NOT NULL)",
         file_);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

EvaluationStore::~EvaluationStore() {
  try {
    Commit();
  } catch (const InputError&) {
    // Records that cannot be committed are not stored: a rerun computes them again.
  }
  sqlite3_close(db_);
}

std::optional<StoredEvaluation> EvaluationStore::Find(const std::string& design) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT ok, reason, output, wall_time FROM evaluations WHERE design = ?",
              file_);
  const std::string key = Key(design);
  sqlite3_bind_text(s.get(), 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  const int rc = sqlite3_step(s.get());
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) throw InputError(file_ + ": evaluation store error: " + sqlite3_errmsg(db_));
  StoredEvaluation e;
  e.ok = sqlite3_column_int(s.get(), 0) != 0;
  e.reason = Text(s.get(), 1);
  e.output = Text(s.get(), 2);
  e.wall_time = sqlite3_column_double(s.get(), 3);
  return e;
}

void EvaluationStore::Put(const std::string& design, const StoredEvaluation& e) {
  std::lock_guard lock(mutex_);
  WriteLocked(design, e);
  CommitLocked();
}

void EvaluationStore::Buffer(const std::string& design, const StoredEvaluation& e) {
  std::lock_guard lock(mutex_);
  WriteLocked(design, e);
}

void EvaluationStore::Commit() {
  std::lock_guard lock(mutex_);
  CommitLocked();
}

void EvaluationStore::WriteLocked(const std::string& design, const StoredEvaluation& e) {
  if (!open_transaction_) {
    Exec(db_, "BEGIN", file_);
    open_transaction_ = true;
  }
  Statement s(db_,
              "INSERT OR REPLACE INTO evaluations (design, ok, reason, output, wall_time)"
              " VALUES (?, ?, ?, ?, ?)",
              file_);
  const std::string key = Key(design);
  sqlite3_bind_text(s.get(), 1, key.data(), static_cast<int>(key.size()), SQLITE_STATIC);
  sqlite3_bind_int(s.get(), 2, e.ok ? 1 : 0);
  sqlite3_bind_text(s.get(), 3, e.reason.data(), static_cast<int>(e.reason.size()), SQLITE_STATIC);
  sqlite3_bind_text(s.get(), 4, e.output.data(), static_cast<int>(e.output.size()), SQLITE_STATIC);
  sqlite3_bind_double(s.get(), 5, e.wall_time);
  if (sqlite3_step(s.get()) != SQLITE_DONE) {
    throw InputError(file_ + ": cannot write the evaluation store: " + sqlite3_errmsg(db_));
  }
}

void EvaluationStore::CommitLocked() {
  if (!open_transaction_) return;
  // Cleared first: a failed COMMIT leaves SQLite to roll the transaction back.
  open_transaction_ = false;
  Exec(db_, "COMMIT", file_);
}

long long EvaluationStore::Count() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM evaluations", file_);
  if (sqlite3_step(s.get()) != SQLITE_ROW) return 0;
  return sqlite3_column_int64(s.get(), 0);
}

}  // namespace halfcar
