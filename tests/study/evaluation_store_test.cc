#include "study/evaluation_store.h"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

fs::path TempFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("halfcar_store_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / name;
  fs::remove(file);
  fs::remove(file.string() + "-wal");
  fs::remove(file.string() + "-shm");
  return file;
}

TEST(EvaluationStore, StoresAndFindsByExactDesign) {
  const fs::path file = TempFile("a.sqlite");
  EvaluationStore store(file.string());
  EXPECT_EQ(store.Count(), 0);
  EXPECT_FALSE(store.Find("{\"x\":1.0}"));
  store.Put("{\"x\":1.0}", {true, "", "{\"rms\":1}", 0.25});
  store.Put("{\"x\":2.0}", {false, "no stabilizing solution", "", 0.5});
  EXPECT_EQ(store.Count(), 2);
  const auto a = store.Find("{\"x\":1.0}");
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->ok);
  EXPECT_EQ(a->output, "{\"rms\":1}");
  EXPECT_EQ(a->wall_time, 0.25);
  const auto b = store.Find("{\"x\":2.0}");
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->ok);
  EXPECT_EQ(b->reason, "no stabilizing solution");
  EXPECT_FALSE(store.Find("{\"x\":1.00}"));  // the key is the exact text
}

TEST(EvaluationStore, SurvivesReopening) {
  const fs::path file = TempFile("b.sqlite");
  {
    EvaluationStore store(file.string());
    store.Put("d", {true, "", "{}", 1.0});
  }
  EvaluationStore again(file.string());
  EXPECT_EQ(again.Count(), 1);
  ASSERT_TRUE(again.Find("d"));
}

TEST(EvaluationStore, RecordsOfAnotherProgramVersionAreNotReused) {
  const fs::path file = TempFile("v.sqlite");
  {
    EvaluationStore store(file.string());
    store.Put("d", {true, "", "{}", 1.0});
    store.Put("e", {true, "", "{\"older\":1}", 1.0});
  }
  // The group holding "e" relabelled as written by another version of halfcar.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE record_groups SET version = '0.0.1' WHERE id = 2", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  EXPECT_EQ(sqlite3_changes(db), 1);
  sqlite3_close(db);
  EvaluationStore again(file.string());
  EXPECT_TRUE(again.Find("d"));
  EXPECT_FALSE(again.Find("e"));
  EXPECT_EQ(again.Count(), 1);
}

TEST(EvaluationStore, ConcurrentWritersLoseNothing) {
  const fs::path file = TempFile("c.sqlite");
  EvaluationStore store(file.string());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&store, t]() {
      for (int i = 0; i < 50; ++i) store.Put(std::to_string(t * 1000 + i), {true, "", "{}", 0});
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(store.Count(), 200);
}

TEST(EvaluationStore, BufferedRecordsAreOneTransaction) {
  const fs::path file = TempFile("t.sqlite");
  EvaluationStore store(file.string());
  for (int i = 0; i < 100; ++i) store.Buffer(std::to_string(i), {true, "", "{}", 0});
  // Visible here at once, elsewhere only once committed.
  EXPECT_EQ(store.Count(), 100);
  EXPECT_TRUE(store.Find("42"));
  EXPECT_EQ(EvaluationStore(file.string()).Count(), 0);
  store.Commit();
  EXPECT_EQ(EvaluationStore(file.string()).Count(), 100);
  store.Buffer("100", {true, "", "{}", 0});
  store.Put("101", {true, "", "{}", 0});  // commits what was buffered too
  EXPECT_EQ(EvaluationStore(file.string()).Count(), 102);
  store.Buffer("102", {true, "", "{}", 0});
}

TEST(EvaluationStore, ClosingCommitsBufferedRecords) {
  const fs::path file = TempFile("u.sqlite");
  {
    EvaluationStore store(file.string());
    store.Buffer("a", {true, "", "{}", 0});
  }
  EXPECT_EQ(EvaluationStore(file.string()).Count(), 1);
}

std::string FileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A store of `count` records, closed (so its WAL is checkpointed into the main file).
void FillStore(const fs::path& file, int count) {
  EvaluationStore store(file.string());
  for (int i = 0; i < count; ++i) {
    store.Buffer("design " + std::to_string(i),
                 {true, "", "{\"rms\": " + std::to_string(0.001 * i) + "}", 0.5});
  }
}

TEST(EvaluationStore, ANonDatabaseFileIsSetAsideAndANewStoreBegun) {
  const fs::path file = TempFile("d.sqlite");
  fs::remove(file.string() + ".damaged");
  const std::string junk = "this is not a database, just some text that is long enough to matter\n";
  std::ofstream(file, std::ios::binary) << junk;
  EvaluationStore store(file.string());
  EXPECT_EQ(store.recovery(),
            "the evaluation store was damaged (file is not a database); set aside as "
            "d.sqlite.damaged, its evaluations are recomputed");
  EXPECT_EQ(FileText(file.string() + ".damaged"), junk);  // kept for inspection, untouched
  EXPECT_EQ(store.Count(), 0);
  store.Put("a", {true, "", "{}", 0});
  EXPECT_TRUE(store.Find("a"));
  // A path that cannot be opened at all is still an error.
  EXPECT_THROW(EvaluationStore("/nonexistent_dir_halfcar/x.sqlite"), InputError);
}

TEST(EvaluationStore, ATruncatedStoreIsSetAsideNotRead) {
  const fs::path file = TempFile("t.sqlite");
  for (const char* s : {".damaged", ".damaged.2"}) fs::remove(file.string() + s);
  FillStore(file, 2000);
  const auto size = fs::file_size(file);
  ASSERT_GT(size, 40000u);  // several pages, so that half of them are missing below
  fs::resize_file(file, size / 2);
  EvaluationStore store(file.string());
  EXPECT_NE(store.recovery().find("the evaluation store was damaged ("), std::string::npos);
  EXPECT_NE(store.recovery().find("set aside as t.sqlite.damaged,"), std::string::npos)
      << store.recovery();
  EXPECT_EQ(store.Count(), 0);
  EXPECT_FALSE(store.Find("design 1"));
}

TEST(EvaluationStore, ARecordWhoseContentChangedIsNotReturned) {
  const fs::path file = TempFile("c.sqlite");
  FillStore(file, 3);
  {
    // One digit of a stored result changed behind the store's back.
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    sqlite3_stmt* read = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT id, records FROM record_groups", -1, &read, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(read), SQLITE_ROW);
    const sqlite3_int64 id = sqlite3_column_int64(read, 0);
    std::string records(static_cast<const char*>(sqlite3_column_blob(read, 1)),
                        static_cast<size_t>(sqlite3_column_bytes(read, 1)));
    sqlite3_finalize(read);
    const size_t at = records.find("0.002");
    ASSERT_NE(at, std::string::npos);
    records[at + 4] = '3';
    sqlite3_stmt* write = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, "UPDATE record_groups SET records = ? WHERE id = ?", -1,
                                 &write, nullptr),
              SQLITE_OK);
    sqlite3_bind_blob(write, 1, records.data(), static_cast<int>(records.size()), SQLITE_STATIC);
    sqlite3_bind_int64(write, 2, id);
    ASSERT_EQ(sqlite3_step(write), SQLITE_DONE);
    sqlite3_finalize(write);
    EXPECT_EQ(sqlite3_changes(db), 1);
    sqlite3_close(db);
  }
  EvaluationStore store(file.string());
  EXPECT_EQ(store.recovery(), "");  // the file itself is sound
  EXPECT_TRUE(store.Find("design 1"));
  EXPECT_FALSE(store.Find("design 2"));
  EXPECT_EQ(store.damaged_records(), 1);
  // Storing the recomputed result replaces the damaged record.
  store.Put("design 2", {true, "", "{\"rms\": 0.002}", 0.5});
  EXPECT_EQ(store.Find("design 2")->output, "{\"rms\": 0.002}");
  EXPECT_EQ(EvaluationStore(file.string()).Find("design 2")->output, "{\"rms\": 0.002}");
}

// More records than a group holds, in several commits, some replaced: every one found as last
// written after reopening.
TEST(EvaluationStore, ManyGroupsReadBackTheLatestRecordOfEachKey) {
  const fs::path file = TempFile("g.sqlite");
  {
    EvaluationStore store(file.string());
    for (int i = 0; i < 1000; ++i) {
      store.Buffer("k" + std::to_string(i), {i % 7 != 0, i % 7 ? "" : "failed", std::string(i % 50, 'x'), 0.001 * i});
      if (i % 300 == 299) store.Commit();
    }
    for (int i = 0; i < 1000; i += 10) store.Buffer("k" + std::to_string(i), {true, "", "again", 1.0});
  }
  EvaluationStore store(file.string());
  EXPECT_EQ(store.Count(), 1000);
  for (int i = 999; i >= 0; --i) {
    const auto e = store.Find("k" + std::to_string(i));
    ASSERT_TRUE(e) << i;
    if (i % 10 == 0) {
      EXPECT_EQ(e->output, "again") << i;
    } else {
      EXPECT_EQ(e->ok, i % 7 != 0) << i;
      EXPECT_EQ(e->output, std::string(i % 50, 'x')) << i;
      EXPECT_EQ(e->wall_time, 0.001 * i) << i;
    }
  }
  EXPECT_FALSE(store.Find("k1000"));
  EXPECT_EQ(store.damaged_records(), 0);
}

TEST(EvaluationStore, AStoreOfTheOlderLayoutIsEmptiedNotMisread) {
  const fs::path file = TempFile("o.sqlite");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db,
                           "CREATE TABLE evaluations (design TEXT PRIMARY KEY, ok INTEGER NOT NULL,"
                           " reason TEXT NOT NULL, output TEXT NOT NULL, wall_time REAL NOT NULL);"
                           "INSERT INTO evaluations VALUES ('x', 1, '', '{}', 0);",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  EvaluationStore store(file.string());
  EXPECT_EQ(store.Count(), 0);
  store.Put("x", {true, "", "{}", 0});
  EXPECT_EQ(EvaluationStore(file.string()).Count(), 1);  // reopened: the new layout stays
}

}  // namespace
}  // namespace halfcar
