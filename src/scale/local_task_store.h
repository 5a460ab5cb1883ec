#pragma once
// The live copy of a task database (docs/scaling.md): while task i runs, its database is
// a private file on the local disk ($TMPDIR, else /tmp), started from the published
// MAIN.tasks/task-<i>.db when there is one; the runner publishes snapshots of it over that
// file. The copy is removed when this object goes.
#include <string>

namespace rheo {

class LocalTaskStore {
 public:
  LocalTaskStore(const std::string& main_db, int task);
  ~LocalTaskStore();
  LocalTaskStore(const LocalTaskStore&) = delete;
  LocalTaskStore& operator=(const LocalTaskStore&) = delete;

  const std::string& local_path() const { return local_; }          // the live database
  const std::string& published_path() const { return published_; }  // MAIN.tasks/task-<i>.db

 private:
  std::string published_;
  std::string local_;
};

}  // namespace rheo
