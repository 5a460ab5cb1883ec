#pragma once
// Opening an existing database only to read it (status, query, series, flow-curve, the
// task databases that status and run read). A WAL database needs its -shm file next to it
// even to be read; on read-only media (a read-only mount or directory) it cannot be
// created, so the file is opened again as immutable (no locks, no -shm), with a note on
// stderr saying so. Only there: where the directory can be written, a writer may be at
// work, and the first error is thrown.
#include <memory>
#include <string>

namespace rheo {
namespace sqlite { class Connection; }

// SQLITE_OPEN_READONLY, busy timeout set, PRAGMA query_only; the path checked by
// check_existing_db_path. Throws sqlite::SqliteError when the file cannot be read either way.
std::unique_ptr<sqlite::Connection> open_read_only_connection(const std::string& path);

// The `file:` URI of `path` with immutable=1 (absolute, '%', '?' and '#' escaped).
std::string immutable_uri(const std::string& path);

}  // namespace rheo
