// The store against hostile or unlucky conditions (issue 14): processes creating one new
// file at once, user SQL that calls unsafe functions or runs without end, --db paths that
// are not regular files, a task database that is garbage.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sched.h>
#include <stdlib.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "scale/collected_status.h"
#include "scale/task_store.h"
#include "common/input_error.h"
#include "store/db_path.h"
#include "store/read_only_open.h"
#include "store/read_only_query.h"
#include "store/results_store.h"
#include "store/schema.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {
using test_support::TempDir;
namespace fs = std::filesystem;

PointRecord point(int k) {
  PointRecord record;
  record.hash = fmt::format("{:016x}", 0xabc000 + k);
  record.json = fmt::format(R"({{"phi":{}}})", 0.4 + 0.01 * k);
  record.point.phi = 0.4 + 0.01 * k;
  record.point.a_over_L = 0.07;
  record.point.strain = 1;
  record.settings.n_large = 100;
  record.settings.n_small = 100;
  record.settings.shear_rate = 1e-3;
  record.settings.fluid_viscosity = 0.1;
  return record;
}

std::vector<PointRecord> points(int n) {
  std::vector<PointRecord> records;
  for (int k = 0; k < n; ++k) records.push_back(point(k));
  return records;
}

// A store with one campaign of `n` points and one done run, for the query tests.
void make_store(const std::string& path, int n = 3) {
  ResultsStore store = ResultsStore::open(path);
  const auto id = store.upsert_campaign("c", R"({"name":"c"})");
  store.add_points(id, points(n));
}

std::int64_t count(const std::string& db, const std::string& table) {
  sqlite::Connection connection(db, SQLITE_OPEN_READONLY);
  return connection.scalar_int("SELECT count(*) FROM " + table);
}

// ---- finding 2: creating one new file from many processes at once ------------------------

// Forks `children` processes that wait on a pipe, then all open `path` and register the
// same campaign and points at once. Returns the number of children that failed; their
// errors are on stderr.
int open_at_once(const std::string& path, int children) {
  int gate[2];
  if (pipe(gate) != 0) throw std::runtime_error("pipe failed");
  std::vector<pid_t> pids;
  for (int c = 0; c < children; ++c) {
    const pid_t pid = fork();
    if (pid == 0) {
      close(gate[1]);
      char byte;
      (void)!read(gate[0], &byte, 1);  // returns at EOF: when the parent closes the gate
      try {
        ResultsStore store = ResultsStore::open(path);
        const auto id = store.upsert_campaign("race", R"({"name":"race"})");
        store.add_points(id, points(4));
      } catch (const std::exception& e) {
        fmt::print(stderr, "child {}: {}\n", c, e.what());
        _exit(1);
      }
      _exit(0);
    }
    pids.push_back(pid);
  }
  close(gate[0]);
  close(gate[1]);  // open the gate
  int failed = 0;
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failed;
  }
  return failed;
}

TEST(ConcurrentCreation, EightProcessesOpenANewFileAtOnceWithoutFailureOrDuplicate) {
  TempDir dir;
  // Each round is a new file; the race (a "database is locked" from PRAGMA journal_mode,
  // or the schema seen half-way) showed in about one round of ten before the fix.
  for (int round = 0; round < 40; ++round) {
    const std::string db = dir.file(fmt::format("new-{}.db", round));
    ASSERT_EQ(open_at_once(db, 8), 0) << "round " << round;
    EXPECT_EQ(count(db, "campaigns"), 1);
    EXPECT_EQ(count(db, "points"), 4);
    EXPECT_EQ(count(db, "campaign_points"), 4);
    sqlite::Connection connection(db, SQLITE_OPEN_READONLY);
    EXPECT_EQ(connection.scalar_int("PRAGMA user_version"), latest_schema_version());
  }
}

TEST(ConcurrentCreation, JournalModeIsRetriedWhileAnotherConnectionHoldsTheLock) {
  TempDir dir;
  const std::string db = dir.file("locked.db");
  sqlite::Connection holder(db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  holder.exec("CREATE TABLE t (x); BEGIN IMMEDIATE; INSERT INTO t VALUES (1)");
  sqlite::Connection other(db, SQLITE_OPEN_READWRITE);
  // Held for the whole timeout: the retry gives up with SQLITE_BUSY, it does not hang.
  EXPECT_THROW(sqlite::set_journal_mode(other, "WAL", 200), sqlite::SqliteError);
  holder.exec("COMMIT");
  EXPECT_EQ(sqlite::set_journal_mode(other, "WAL", 200), "wal");
}

// ---- finding 4: user SQL on a defensive connection -------------------------------------

class UserSql : public ::testing::Test {
 protected:
  void SetUp() override { make_store(db); }
  TempDir dir;
  std::string db = dir.file("q.db");
};

std::string refusal(const std::string& db, const std::string& sql, double seconds = 60) {
  try {
    run_read_only_query(db, sql, seconds);
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--sql");
    return e.what();
  }
  return "(no error)";
}

TEST_F(UserSql, Fts3TokenizerIsRefusedInEitherForm) {
  EXPECT_NE(refusal(db, "SELECT fts3_tokenizer('simple')").find("fts3_tokenizer"),
            std::string::npos);
  EXPECT_NE(refusal(db, "SELECT fts3_tokenizer('x', X'0000000000000000')")
                .find("fts3_tokenizer"),
            std::string::npos);
  EXPECT_NE(refusal(db, "SELECT phi FROM results WHERE fts3_tokenizer('simple') IS NOT NULL")
                .find("not allowed"),
            std::string::npos);
}

TEST_F(UserSql, LoadExtensionAndUnknownFunctionsAreRefused) {
  EXPECT_NE(refusal(db, "SELECT load_extension('/tmp/x.so')").find("not allowed"),
            std::string::npos);
  EXPECT_NE(refusal(db, "SELECT sqlite_compileoption_get(0)").find("not allowed"),
            std::string::npos);
}

TEST_F(UserSql, AnEndlessRecursiveQueryStopsAtTheTimeLimit) {
  const std::string message =
      refusal(db, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) "
                  "SELECT count(*) FROM n", 0.3);
  EXPECT_NE(message.find("time limit"), std::string::npos) << message;
}

TEST_F(UserSql, HugeValuesAreRefused) {
  EXPECT_NE(refusal(db, "SELECT length(zeroblob(1e9))").find("too big"), std::string::npos);
  EXPECT_NE(refusal(db, "SELECT length(randomblob(1e9))").find("too big"), std::string::npos);
}

TEST_F(UserSql, OrdinaryQueriesAndTheViewsStillWork) {
  auto rows = run_read_only_query(db, "SELECT count(*), sum(phi), max(phi) FROM results");
  ASSERT_EQ(rows.rows.size(), 1u);
  EXPECT_EQ(std::get<std::int64_t>(rows.rows[0][0]), 3);
  rows = run_read_only_query(
      db, "SELECT json_extract(spec_json, '$.name'), spec_json ->> '$.name', upper(name), "
          "round(sqrt(4.0), 1), coalesce(NULL, 'x'), printf('%5.2f', 1.5), "
          "datetime(created_at) IS NOT NULL FROM campaigns");
  ASSERT_EQ(rows.rows.size(), 1u);
  EXPECT_EQ(std::get<std::string>(rows.rows[0][0]), "c");
  EXPECT_EQ(std::get<std::string>(rows.rows[0][1]), "c");
  rows = run_read_only_query(db,
                             "SELECT phi, row_number() OVER (ORDER BY phi DESC), "
                             "group_concat(status) OVER () FROM results ORDER BY phi");
  EXPECT_EQ(rows.rows.size(), 3u);
  rows = run_read_only_query(db, "SELECT count(*) FROM samples");
  EXPECT_EQ(std::get<std::int64_t>(rows.rows[0][0]), 0);
  rows = run_read_only_query(db, "SELECT name FROM pragma_table_info('runs') LIMIT 1");
  EXPECT_EQ(rows.rows.size(), 1u);
  rows = run_read_only_query(
      db, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 1000) "
          "SELECT count(*) FROM n");
  EXPECT_EQ(std::get<std::int64_t>(rows.rows[0][0]), 1000);
  // status's and flow-curve's own queries go through the same path.
  const ResultsStore store = ResultsStore::open_read_only(db);
  EXPECT_EQ(store.query("SELECT * FROM results WHERE 1 AND (phi > 0.405)").rows.size(), 2u);
}

// ---- finding 6: a --db that is not a regular file -----------------------------------

TEST(DbPath, DevicesAreRefusedAndNothingIsCreatedNextToThem) {
  const bool journal_before = fs::exists("/dev/null-journal");
  EXPECT_THROW(check_writable_db_path("/dev/null"), InputError);
  EXPECT_THROW(check_existing_db_path("/dev/null"), InputError);
  try {
    ResultsStore::open("/dev/null");
    ADD_FAILURE() << "opened /dev/null";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--db");
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResultsStore::open_read_only("/dev/null"), InputError);
  EXPECT_THROW(run_read_only_query("/dev/null", "SELECT 1"), InputError);
  if (!journal_before) {
    EXPECT_FALSE(fs::exists("/dev/null-journal"));
  }
}

TEST(DbPath, AFifoIsRefusedWithoutOpeningIt) {
  TempDir dir;
  const std::string fifo = dir.file("fifo.db");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Opening it would block until a writer comes: the checks only stat() it.
  alarm(20);
  EXPECT_THROW(check_existing_db_path(fifo), InputError);
  EXPECT_THROW(check_writable_db_path(fifo), InputError);
  EXPECT_THROW(ResultsStore::open_read_only(fifo), InputError);
  EXPECT_THROW(ResultsStore::open(fifo), InputError);
  alarm(0);
}

TEST(DbPath, ALinkToADatabaseIsFine) {
  TempDir dir;
  make_store(dir.file("real.db"));
  fs::create_symlink(dir.file("real.db"), dir.file("link.db"));
  EXPECT_NO_THROW(check_writable_db_path(dir.file("link.db")));
  EXPECT_EQ(ResultsStore::open_read_only(dir.file("link.db")).status_table().rows.size(), 1u);
}

// ---- finding 5: the immutable fallback (the read-only mount itself: test_store_hostile.sh)

TEST(ReadOnlyOpen, ImmutableUriEscapesTheCharactersOfAUri) {
  EXPECT_EQ(immutable_uri("/a b/x%y?z#w.db"), "file:/a b/x%25y%3Fz%23w.db?mode=ro&immutable=1");
  EXPECT_EQ(immutable_uri("rel.db").rfind("file:/", 0), 0u);
}

// Runs `check` in a child process whose view of `dir` is a read-only bind mount (a mount
// namespace of its own, so nothing changes outside it). Returns the child's exit status,
// or -1 when mounts are not possible here (not root): the caller skips.
int in_read_only_mount(const std::string& dir, const std::function<bool()>& check) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (unshare(CLONE_NEWNS) != 0 ||
        mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        mount(dir.c_str(), dir.c_str(), nullptr, MS_BIND, nullptr) != 0 ||
        mount(nullptr, dir.c_str(), nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0)
      _exit(99);
    bool ok = false;
    try {
      ok = check();
    } catch (const std::exception& e) {
      fmt::print(stderr, "in the read-only mount: {}\n", e.what());
    }
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 99) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// A WAL database on a read-only mount: a plain read-only open cannot create the -shm
// (SQLITE_CANTOPEN at the first read); the fallback reads it as immutable.
TEST(ReadOnlyOpen, AWalDatabaseOnAReadOnlyMountIsReadImmutable) {
  TempDir dir;
  const std::string db = dir.file("ro/wal.db");
  fs::create_directory(dir.file("ro"));
  make_store(db);
  ASSERT_FALSE(fs::exists(db + "-shm"));  // the last connection closed cleanly
  const int plain = in_read_only_mount(dir.file("ro"), [&] {
    sqlite::Connection connection(db, SQLITE_OPEN_READONLY);
    connection.scalar_int("SELECT count(*) FROM sqlite_schema");
    return true;
  });
  if (plain == -1) GTEST_SKIP() << "no read-only bind mount here (needs root)";
  EXPECT_NE(plain, 0) << "a plain open read the store: the mount is not read-only";
  EXPECT_EQ(in_read_only_mount(dir.file("ro"), [&] {
              return ResultsStore::open_read_only(db).status_table().rows.size() == 1 &&
                     run_read_only_query(db, "SELECT count(*) FROM points").rows.size() == 1;
            }),
            0);
  // Writing is refused as an input error on --db, before sqlite is asked.
  EXPECT_EQ(in_read_only_mount(dir.file("ro"), [&] {
              try {
                ResultsStore::open(db);
              } catch (const InputError& e) {
                return e.field() == "--db" &&
                       std::string(e.what()).find("Read-only file system") != std::string::npos;
              }
              return false;
            }),
            0);
}

// ---- finding 7: one garbage task database ------------------------------------------

TEST(CollectedStatus, AGarbageTaskDatabaseIsReportedAndTheOthersAreRead) {
  TempDir dir;
  const std::string main_db = dir.file("main.db");
  fs::create_directory(task_store_dir(main_db));
  make_store(task_store_path(main_db, 0), 2);
  std::ofstream(task_store_path(main_db, 1)) << "garbage\n";
  make_store(task_store_path(main_db, 2), 3);
  std::vector<UnreadableStore> unreadable;
  const auto collected = collect_points(main_db, 10, &unreadable);
  EXPECT_EQ(collected.size(), 3u);  // the points of task 0 are among those of task 2
  ASSERT_EQ(unreadable.size(), 1u);
  EXPECT_EQ(unreadable[0].path, task_store_path(main_db, 1));
  EXPECT_NE(unreadable[0].reason.find("not a database"), std::string::npos)
      << unreadable[0].reason;
  // Without a list to report it in, the error is thrown as before (array --dry-run).
  EXPECT_ANY_THROW(collect_points(main_db, 10));
}

}  // namespace
}  // namespace rheo
