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

// The layout this code writes (PRAGMA user_version): 2 added the checksum column, 3 groups of
// records with their keys apart.
constexpr int kSchemaVersion = 3;
// The most records a group row holds.
constexpr size_t kGroupSize = 256;
// A key's entry in a group's keys: digest (2 x 8 bytes), offset and size of the record.
constexpr size_t kKeyEntry = 24;

template <typename T>
void Append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
bool Take(std::string_view& in, T& v) {
  if (in.size() < sizeof v) return false;
  std::memcpy(&v, in.data(), sizeof v);
  in.remove_prefix(sizeof v);
  return true;
}
bool TakeBytes(std::string_view& in, std::string_view& bytes) {
  std::uint32_t size = 0;
  if (!Take(in, size) || in.size() < size) return false;
  bytes = in.substr(0, size);
  in.remove_prefix(size);
  return true;
}

// A record's bytes: key, ok, reason, output, wall time, then XXH3 of all of it. SQLite
// checks its pages' structure, not their content, so a flipped byte inside a stored number
// would otherwise come back as a wrong result.
void AppendRecord(std::string& out, std::string_view key, const StoredEvaluation& e) {
  const size_t start = out.size();
  Append(out, static_cast<std::uint32_t>(key.size()));
  out.append(key);
  Append(out, static_cast<std::uint8_t>(e.ok ? 1 : 0));
  Append(out, static_cast<std::uint32_t>(e.reason.size()));
  out.append(e.reason);
  Append(out, static_cast<std::uint32_t>(e.output.size()));
  out.append(e.output);
  Append(out, e.wall_time);
  Append(out, static_cast<std::uint64_t>(XXH3_64bits(out.data() + start, out.size() - start)));
}

// The record of `key` in `bytes`; nullopt if the bytes are not its whole, unchanged record.
std::optional<StoredEvaluation> ParseRecord(std::string_view bytes, std::string_view key) {
  std::string_view in = bytes, stored_key, reason, output;
  std::uint8_t ok = 0;
  StoredEvaluation e;
  std::uint64_t checksum = 0;
  if (!TakeBytes(in, stored_key) || !Take(in, ok) || !TakeBytes(in, reason) ||
      !TakeBytes(in, output) || !Take(in, e.wall_time)) {
    return std::nullopt;
  }
  const size_t covered = bytes.size() - in.size();
  if (!Take(in, checksum) || !in.empty() || checksum != XXH3_64bits(bytes.data(), covered) ||
      stored_key != key) {
    return std::nullopt;
  }
  e.ok = ok != 0;
  e.reason = std::string(reason);
  e.output = std::string(output);
  return e;
}

std::string_view ColumnBytes(sqlite3_stmt* stmt, int column) {
  const void* data = sqlite3_column_blob(stmt, column);
  const int size = sqlite3_column_bytes(stmt, column);
  return data ? std::string_view(static_cast<const char*>(data), static_cast<size_t>(size))
              : std::string_view();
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
    if (UserVersion(db_, file_) == kSchemaVersion) {
      ReadIndexLocked();
      return "";
    }
    Exec(db_, "BEGIN IMMEDIATE", file_);
    if (UserVersion(db_, file_) != kSchemaVersion) {
      // A new file, or an older layout: its records are recomputed.
      Exec(db_, "DROP TABLE IF EXISTS evaluations", file_);
      Exec(db_, "DROP TABLE IF EXISTS record_groups", file_);
      Exec(db_,
           "CREATE TABLE record_groups (id INTEGER PRIMARY KEY, version TEXT NOT NULL,"
           " keys BLOB NOT NULL, records BLOB NOT NULL)",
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
  sqlite3_finalize(select_);
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

EvaluationStore::Digest EvaluationStore::DigestOf(std::string_view design) {
  const XXH128_hash_t h = XXH3_128bits(design.data(), design.size());
  return {h.low64, h.high64};
}

void EvaluationStore::ReadIndexLocked() {
  Statement s(db_, "SELECT id, version, keys FROM record_groups ORDER BY id", file_);
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    const std::int64_t group = sqlite3_column_int64(s.get(), 0);
    next_group_ = std::max(next_group_, group + 1);
    // Records of another version of halfcar are not reused: its solver may give other numbers.
    if (reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1)) != std::string_view(kVersion)) {
      continue;
    }
    std::string_view keys = ColumnBytes(s.get(), 2);
    while (keys.size() >= kKeyEntry) {
      Digest d;
      Place p{group, 0, 0};
      Take(keys, d.low);
      Take(keys, d.high);
      Take(keys, p.offset);
      Take(keys, p.size);
      index_[d] = p;
    }
  }
  if (rc != SQLITE_DONE) throw InputError(file_ + ": evaluation store error: " + sqlite3_errmsg(db_));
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
  const auto it = index_.find(DigestOf(design));
  if (it == index_.end()) return std::nullopt;
  const Place& p = it->second;
  std::string_view records;
  if (p.group < 0) {
    records = pending_records_;
  } else {
    if (cached_group_ != p.group) {
      sqlite3_stmt* s = PreparedLocked(select_, "SELECT records FROM record_groups WHERE id = ?");
      const ResetOnExit reset{s};
      sqlite3_bind_int64(s, 1, p.group);
      const int rc = sqlite3_step(s);
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
        throw InputError(file_ + ": evaluation store error: " + sqlite3_errmsg(db_));
      }
      cached_records_ = rc == SQLITE_ROW ? std::string(ColumnBytes(s, 0)) : std::string();
      cached_group_ = p.group;
    }
    records = cached_records_;
  }
  std::optional<StoredEvaluation> e;
  if (static_cast<size_t>(p.offset) + p.size <= records.size()) {
    e = ParseRecord(records.substr(p.offset, p.size), design);
  }
  if (!e) ++damaged_records_;  // recomputed, and replaced when the new result is stored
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
  const Digest d = DigestOf(design);
  const size_t offset = pending_records_.size();
  AppendRecord(pending_records_, design, e);
  const Place p{-1, static_cast<std::uint32_t>(offset),
                static_cast<std::uint32_t>(pending_records_.size() - offset)};
  Append(pending_keys_, d.low);
  Append(pending_keys_, d.high);
  Append(pending_keys_, p.offset);
  Append(pending_keys_, p.size);
  index_[d] = p;
  if (pending_keys_.size() >= kGroupSize * kKeyEntry) WriteGroupLocked();
}

void EvaluationStore::WriteGroupLocked() {
  if (pending_keys_.empty()) return;
  if (!open_transaction_) {
    Exec(db_, "BEGIN", file_);
    open_transaction_ = true;
  }
  sqlite3_stmt* s = PreparedLocked(
      insert_, "INSERT INTO record_groups (id, version, keys, records) VALUES (?, ?, ?, ?)");
  {
    const ResetOnExit reset{s};
    sqlite3_bind_int64(s, 1, next_group_);
    sqlite3_bind_text(s, 2, kVersion, -1, SQLITE_STATIC);
    sqlite3_bind_blob(s, 3, pending_keys_.data(), static_cast<int>(pending_keys_.size()), SQLITE_STATIC);
    sqlite3_bind_blob(s, 4, pending_records_.data(), static_cast<int>(pending_records_.size()),
                      SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) {
      throw InputError(file_ + ": cannot write the evaluation store: " + sqlite3_errmsg(db_));
    }
  }
  // The written records now sit in the new row (unless a later one of the key replaced them).
  std::string_view keys = pending_keys_;
  while (keys.size() >= kKeyEntry) {
    Digest d;
    std::uint32_t offset = 0, size = 0;
    Take(keys, d.low);
    Take(keys, d.high);
    Take(keys, offset);
    Take(keys, size);
    Place& p = index_[d];
    if (p.group < 0 && p.offset == offset) p.group = next_group_;
  }
  ++next_group_;
  pending_keys_.clear();
  pending_records_.clear();
}

void EvaluationStore::CommitLocked() {
  WriteGroupLocked();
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
  return static_cast<long long>(index_.size());
}

}  // namespace halfcar
