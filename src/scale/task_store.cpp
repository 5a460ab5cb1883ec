#include "scale/task_store.h"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "store/read_only_open.h"
#include "store/sqlite_connection.h"

namespace fs = std::filesystem;

namespace rheo {

std::string task_store_dir(const std::string& main_db) { return main_db + ".tasks"; }

std::string task_store_path(const std::string& main_db, int task) {
  return (fs::path(task_store_dir(main_db)) / ("task-" + std::to_string(task) + ".db")).string();
}

std::vector<std::string> task_store_files(const std::string& main_db) {
  std::vector<std::string> files;
  std::error_code ec;
  const fs::path dir = task_store_dir(main_db);
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("task-", 0) == 0 && entry.path().extension() == ".db" &&
        entry.is_regular_file())
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> done_point_hashes(const std::string& path) {
  std::vector<std::string> hashes;
  std::error_code ec;
  if (!fs::exists(path, ec)) return hashes;
  const auto connection = open_read_only_connection(path);
  sqlite::Connection& db = *connection;
  if (db.scalar_int("PRAGMA user_version") == 0) return hashes;
  auto statement = db.prepare("SELECT DISTINCT point_hash FROM runs WHERE status = 'done'");
  while (statement.step()) hashes.push_back(statement.column_text(0));
  return hashes;
}

}  // namespace rheo
