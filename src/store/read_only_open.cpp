#include "store/read_only_open.h"

#include <fmt/format.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <set>

#include "store/db_path.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace fs = std::filesystem;
namespace {

constexpr int kBusyTimeoutMs = 30000;

// Errors of the first read that say the -shm (or -wal) could not be made next to the file,
// on media where that is so: a file that others may be writing is never read without locks.
bool cannot_make_side_files(const std::string& path, const sqlite::SqliteError& e) {
  const int primary = e.code() & 0xff;
  if (primary != SQLITE_CANTOPEN && primary != SQLITE_READONLY && primary != SQLITE_PERM &&
      primary != SQLITE_IOERR)
    return false;
  const fs::path parent = fs::path(path).parent_path();
  const std::string directory = parent.empty() ? "." : parent.string();
  if (access(directory.c_str(), W_OK) != 0) return true;  // EROFS for root too
  const std::string shm = path + "-shm";
  return access(shm.c_str(), F_OK) == 0 && access(shm.c_str(), W_OK) != 0;
}

std::unique_ptr<sqlite::Connection> open_and_read(const std::string& name, int flags) {
  auto db = std::make_unique<sqlite::Connection>(name, flags);
  sqlite3_busy_timeout(db->handle(), kBusyTimeoutMs);
  // The first read opens the WAL index: this is where read-only media fail.
  db->scalar_int("SELECT count(*) FROM sqlite_schema");
  db->exec("PRAGMA query_only = 1");
  return db;
}

// Once per file and process: status opens the same file several times.
void note_immutable(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> noted;
  std::lock_guard lock(mutex);
  if (!noted.insert(path).second) return;
  fmt::print(stderr,
             "note: --db {}: read-only media (its -shm file cannot be created): opened as "
             "immutable, without locks; changes made meanwhile by another process are not "
             "seen\n",
             path);
  std::error_code ec;
  const auto wal_size = fs::file_size(path + "-wal", ec);
  if (!ec && wal_size > 0) {
    fmt::print(stderr,
               "note: --db {}: its -wal file ({} bytes) is not read: the last commits of "
               "the process that wrote it may be missing\n",
               path, wal_size);
  }
}

}  // namespace

std::string immutable_uri(const std::string& path) {
  const std::string absolute = fs::absolute(path).lexically_normal().string();
  std::string uri = "file:";
  for (const char c : absolute) {
    if (c == '%' || c == '?' || c == '#') {
      uri += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    } else {
      uri += c;
    }
  }
  return uri + "?mode=ro&immutable=1";
}

std::unique_ptr<sqlite::Connection> open_read_only_connection(const std::string& path) {
  check_existing_db_path(path);
  try {
    return open_and_read(path, SQLITE_OPEN_READONLY);
  } catch (const sqlite::SqliteError& e) {
    if (!cannot_make_side_files(path, e)) throw;
    std::unique_ptr<sqlite::Connection> db;
    try {
      db = open_and_read(immutable_uri(path), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
    } catch (const sqlite::SqliteError&) {
      throw e;  // the first error says more
    }
    note_immutable(path);
    return db;
  }
}

}  // namespace rheo
