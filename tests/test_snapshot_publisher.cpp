// Publishing a task database: the published file is a complete rollback-journal database
// (no -wal needed to read it), replaced as a whole by the next snapshot, no .partial left.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "scale/snapshot_publisher.h"
#include "store/sqlite_connection.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Bytes 18 and 19 of the SQLite header: 1 = rollback journal, 2 = WAL.
std::pair<int, int> journal_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char header[20] = {};
  in.read(header, sizeof(header));
  return {header[18], header[19]};
}

std::int64_t rows_in(const fs::path& file) {
  sqlite::Connection db(file.string(), SQLITE_OPEN_READONLY);
  return db.scalar_int("SELECT count(*) FROM t");
}

TEST(SnapshotPublisher, PublishesCompleteRollbackJournalCopiesOfAWalDatabase) {
  const fs::path dir = fresh_dir("snapshot_publisher");
  const fs::path live = dir / "live.db", published = dir / "shared" / "task-0.db";
  fs::create_directories(published.parent_path());
  sqlite::Connection writer(live.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  writer.exec("PRAGMA journal_mode = WAL; CREATE TABLE t(x); INSERT INTO t VALUES (1);");
  ASSERT_EQ(journal_bytes(live), std::make_pair(2, 2));

  SnapshotPublisher publisher(live.string(), published.string());
  publisher.publish();
  EXPECT_EQ(journal_bytes(published), std::make_pair(1, 1));
  EXPECT_EQ(rows_in(published), 1);

  // The same publisher sees the writer's later commits (its connection is kept open).
  writer.exec("INSERT INTO t VALUES (2); INSERT INTO t VALUES (3);");
  publisher.publish();
  EXPECT_EQ(rows_in(published), 3);
  EXPECT_EQ(publisher.count(), 2);
  EXPECT_FALSE(fs::exists(published.string() + ".partial"));
  EXPECT_FALSE(fs::exists(published.string() + "-wal"));
  EXPECT_FALSE(fs::exists(published.string() + "-journal"));
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A task's live copy (rollback journal in memory, no journal file next to it) is published
// by a byte copy: the published file is the live file, bit for bit, after each commit.
TEST(SnapshotPublisher, CopiesARollbackJournalDatabaseByteForByte) {
  const fs::path dir = fresh_dir("snapshot_publisher_bytes");
  const fs::path live = dir / "live.db", published = dir / "shared" / "task-0.db";
  fs::create_directories(published.parent_path());
  sqlite::Connection writer(live.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  writer.exec("PRAGMA journal_mode = MEMORY; CREATE TABLE t(x); INSERT INTO t VALUES (1);");
  ASSERT_EQ(journal_bytes(live), std::make_pair(1, 1));
  ASSERT_FALSE(fs::exists(live.string() + "-journal"));

  SnapshotPublisher publisher(live.string(), published.string());
  publisher.publish();
  EXPECT_EQ(bytes_of(published), bytes_of(live));
  EXPECT_EQ(rows_in(published), 1);

  // The writer keeps working after a publish (the copy took and left no lock of its), and
  // the next publish replaces the file with the new commit.
  writer.exec("BEGIN IMMEDIATE; INSERT INTO t VALUES (2); INSERT INTO t VALUES (3); COMMIT;");
  publisher.publish();
  EXPECT_EQ(bytes_of(published), bytes_of(live));
  EXPECT_EQ(rows_in(published), 3);
  EXPECT_EQ(publisher.count(), 2);
  EXPECT_FALSE(fs::exists(published.string() + ".partial"));
  EXPECT_FALSE(fs::exists(published.string() + "-journal"));
}

}  // namespace
}  // namespace rheo
