#pragma once
// `rheo-campaign merge`: task databases into the main database (docs/scaling.md).
#include <cstdint>
#include <memory>
#include <string>

namespace rheo {

namespace sqlite {
class Connection;
}

struct MergeCounts {
  std::int64_t done_copied = 0;     // done runs added to the main database
  std::int64_t failed_copied = 0;   // failed runs added (their points not done in main)
  std::int64_t already_merged = 0;  // runs of the task file found in main by origin
  std::int64_t skipped_done = 0;    // runs of points already done in main (other origin)
  std::int64_t not_finished = 0;    // running rows of the task file: not copied
};

// Copies the task file's campaigns, points and links, and its done and failed runs with
// their samples and results, into `main_db` (created and migrated if needed), in one
// transaction. Idempotent: a run is identified by its origin (point, host, pid, start
// time); a point done in main gets no second done run, and no failed run after its done
// one. The task file is only read.
MergeCounts merge_task_store(const std::string& main_db, const std::string& task_db);

// The same for many task files: the main database is opened (and migrated) once, not once
// per file (`merge` of an array of hundreds of tasks).
class TaskStoreMerger {
 public:
  explicit TaskStoreMerger(const std::string& main_db);
  ~TaskStoreMerger();
  TaskStoreMerger(const TaskStoreMerger&) = delete;
  TaskStoreMerger& operator=(const TaskStoreMerger&) = delete;
  MergeCounts merge(const std::string& task_db);

 private:
  std::unique_ptr<sqlite::Connection> db_;
};

}  // namespace rheo
