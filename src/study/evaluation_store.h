#pragma once
// Resumable record of design evaluations: an SQLite database in the study's output directory,
// holding for each design key (bytes: a study's keys name its designs by their values,
// study/design_evaluator.h) what its evaluation gave, so a study that is interrupted and
// started again repeats none of the evaluations it already has. Records written by another
// version of halfcar are recomputed rather than trusted.
//
// Layout: one row per group of up to 256 records (what a commit writes at a time), holding
// the records' keys apart from their contents; the store keeps an index of the keys in
// memory (read at opening, about 40 B per record), so that storing a record is an append and
// looking one up costs no query when the design is new. WAL journaling and whole
// transactions leave a consistent database after Ctrl-C or kill -9: a buffered record is
// lost until its commit, never half-written.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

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

  // Thread-safe. Find and Count see buffered records too; of two records of one key the later
  // counts. A record whose checksum does not match its content is not returned (and is
  // counted in damaged_records).
  std::optional<StoredEvaluation> Find(std::string_view design) const;
  // Writes and commits one record (with whatever was buffered).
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
  // Where a record sits: in group row `group` (or, for group == -1, in the records not yet
  // written), `size` bytes from `offset` of its contents.
  struct Place {
    std::int64_t group = -1;
    std::uint32_t offset = 0, size = 0;
  };
  struct Digest {
    std::uint64_t low = 0, high = 0;
    bool operator==(const Digest&) const = default;
  };
  struct DigestHash {
    std::size_t operator()(const Digest& d) const { return static_cast<std::size_t>(d.low); }
  };

  std::string file_;
  sqlite3* db_ = nullptr;
  bool open_transaction_ = false;
  std::string recovery_;
  mutable long long damaged_records_ = 0;
  mutable std::mutex mutex_;
  std::unordered_map<Digest, Place, DigestHash> index_;
  // The records not yet written as a group row: their keys' digests and places, contents.
  std::string pending_keys_, pending_records_;
  std::int64_t next_group_ = 1;
  // The contents of the group row read last (lookups of a resumed run come in order).
  mutable std::int64_t cached_group_ = 0;
  mutable std::string cached_records_;

  // Opens file_ as a sound store and reads its index: "" on success; what is damaged if the
  // file is not one.
  std::string Open();
  void ReadIndexLocked();

  // The insert and the lookup of a group row, prepared once.
  mutable sqlite3_stmt* select_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  sqlite3_stmt* PreparedLocked(sqlite3_stmt*& statement, const char* sql) const;

  void WriteLocked(std::string_view design, const StoredEvaluation& evaluation);
  void WriteGroupLocked();
  void CommitLocked();
  static Digest DigestOf(std::string_view design);
};

}  // namespace halfcar
