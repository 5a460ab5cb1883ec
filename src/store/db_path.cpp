#include "store/db_path.h"

#include <filesystem>
#include <system_error>

#include "spec/input_error.h"

namespace rheo {
namespace fs = std::filesystem;

void check_writable_db_path(const std::string& path) {
  if (path.empty()) throw InputError("--db", path, "the database path is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError("--db", path, "is a directory, not a database file");
  }
  const fs::path parent = fs::path(path).parent_path();
  const fs::path directory = parent.empty() ? fs::path(".") : parent;
  if (!fs::exists(directory, ec)) {
    throw InputError("--db", path, "directory " + directory.string() +
                                       " does not exist (it is not created)");
  }
  if (!fs::is_directory(directory, ec)) {
    throw InputError("--db", path, directory.string() + " is not a directory");
  }
}

void check_existing_db_path(const std::string& path) {
  if (path.empty()) throw InputError("--db", path, "the database path is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError("--db", path, "is a directory, not a database file");
  }
  if (!fs::exists(path, ec)) throw InputError("--db", path, "no such database file");
}

}  // namespace rheo
