#pragma once
// Resumable record of design evaluations: an SQLite database in the study's output directory,
// keyed by the program version and a key that names the design (bytes: a study's keys name
// its designs by their values, study/design_evaluator.h), so a study that is interrupted and
// started again repeats none of the evaluations it already has, and a store left by another
// version of halfcar is recomputed rather than trusted. WAL journaling
// and whole transactions (one per record, or one per group of buffered records) leave a
// consistent database after Ctrl-C or kill -9.
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace halfcar {

struct StoredEvaluation {
  bool ok = false;
  std::string reason;   // why the evaluation failed (empty when ok)
  std::string output;   // what the evaluation gave (bytes: study_tasks.h's records)
  double wall_time = 0; // [s] of the original computation
};

class EvaluationStore {
 public:
  // Opens (creating if needed) the database file. A damaged file (not a database, truncated,
  // failing SQLite's quick_check) is renamed <file>.damaged[.N] and a new store begun; a store
  // of an older layout is emptied. Throws InputError if the file cannot be opened at all.
  explicit EvaluationStore(const std::string& file);
  ~EvaluationStore();
  EvaluationStore(const EvaluationStore&) = delete;
  EvaluationStore& operator=(const EvaluationStore&) = delete;

  // Thread-safe. Find and Count see buffered records too. A record whose checksum does not
  // match its content is not returned (and is counted in damaged_records).
  std::optional<StoredEvaluation> Find(std::string_view design) const;
  // Writes and commits one record (its own transaction).
  void Put(std::string_view design, const StoredEvaluation& evaluation);
  // Writes a record into the open transaction (opening one if needed): many records, one
  // commit. Until Commit they are lost if the process dies, never half-written.
  void Buffer(std::string_view design, const StoredEvaluation& evaluation);
  void Commit();
  long long Count() const;

  const std::string& file() const { return file_; }
  // What was done to a damaged store on opening ("" if it was sound), for the run's log.
  const std::string& recovery() const { return recovery_; }
  // Records found with a wrong checksum so far (they were recomputed).
  long long damaged_records() const;

 private:
  std::string file_;
  sqlite3* db_ = nullptr;
  bool open_transaction_ = false;
  std::string recovery_;
  mutable long long damaged_records_ = 0;
  mutable std::mutex mutex_;

  // Opens file_ as a sound store: "" on success; what is damaged if the file is not one.
  std::string Open();

  // The lookup and the insert, prepared once rather than at every call.
  mutable sqlite3_stmt* find_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  sqlite3_stmt* PreparedLocked(sqlite3_stmt*& statement, const char* sql) const;

  void WriteLocked(std::string_view design, const StoredEvaluation& evaluation);
  void CommitLocked();
};

}  // namespace halfcar
