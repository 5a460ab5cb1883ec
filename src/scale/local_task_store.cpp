#include "scale/local_task_store.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "scale/task_store.h"

namespace fs = std::filesystem;

namespace rheo {

LocalTaskStore::LocalTaskStore(const std::string& main_db, int task)
    : published_(task_store_path(main_db, task)) {
  fs::create_directories(task_store_dir(main_db));
  const char* tmp = std::getenv("TMPDIR");
  local_ = (fs::path(tmp && *tmp ? tmp : "/tmp") /
            fmt::format("rheo-task-{}-{}.db", getpid(), task))
               .string();
  std::error_code ec;
  if (fs::exists(published_, ec))
    fs::copy_file(published_, local_, fs::copy_options::overwrite_existing);
}

LocalTaskStore::~LocalTaskStore() {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(local_ + suffix, ec);
}

}  // namespace rheo
