#pragma once
// Checks on the --db path before sqlite touches it, so that a bad path is an InputError
// (exit 2) that names it, and nothing is created.
#include <string>

namespace rheo {

// For writing: the file may be missing, but its directory must exist (it is not created).
// The file (if present) and its directory must be writable: SQLite keeps its -wal, -shm
// and journal files next to the database.
void check_writable_db_path(const std::string& path);
// For reading: the file must exist.
// Both: a path that exists must be a regular file (or a link to one): sqlite would open a
// device (/dev/null, and create /dev/null-journal next to it) or block on a FIFO.
void check_existing_db_path(const std::string& path);

}  // namespace rheo
