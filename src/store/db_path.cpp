#include "store/db_path.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "common/input_error.h"

namespace rheo {
namespace fs = std::filesystem;
namespace {

// Refuses what exists and is not a regular file (following links); false: nothing there.
bool check_regular_if_present(const std::string& path) {
  if (path.empty()) throw InputError("--db", path, "the database path is empty");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // stat(): never opens the path
  if (!fs::exists(status)) return false;
  if (fs::is_directory(status)) {
    throw InputError("--db", path, "is a directory, not a database file");
  }
  if (!fs::is_regular_file(status)) {
    throw InputError("--db", path,
                     "is not a regular file (a device, FIFO or socket): give the path of a "
                     "database file");
  }
  return true;
}

// access(W_OK) answers EROFS on a read-only file system and EPERM for an immutable file
// even for root, who passes every permission bit.
void check_access(const std::string& path, const std::string& what, const std::string& db) {
  if (access(path.c_str(), W_OK) != 0) {
    const int error = errno;
    throw InputError("--db", db, what + " cannot be written (" + std::strerror(error) +
                                     "); this command writes the database, and SQLite keeps "
                                     "its -wal and -shm files next to it");
  }
}

}  // namespace

void check_writable_db_path(const std::string& path) {
  const bool present = check_regular_if_present(path);
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  const fs::path directory = parent.empty() ? fs::path(".") : parent;
  if (!fs::exists(directory, ec)) {
    throw InputError("--db", path, "directory " + directory.string() +
                                       " does not exist (it is not created)");
  }
  if (!fs::is_directory(directory, ec)) {
    throw InputError("--db", path, directory.string() + " is not a directory");
  }
  if (present) check_access(path, "the file", path);
  check_access(directory.string(), "its directory " + directory.string(), path);
}

void check_existing_db_path(const std::string& path) {
  if (!check_regular_if_present(path)) {
    throw InputError("--db", path, "no such database file");
  }
}

}  // namespace rheo
