// `rheo-campaign merge --db MAIN`: copies the finished runs of every task database of MAIN
// (MAIN.tasks/task-*.db, written by array tasks) into MAIN, one transaction per file;
// idempotent (docs/scaling.md).
#include <fmt/format.h>

#include "cli/commands.h"
#include "scale/merge.h"
#include "scale/task_store.h"
#include "spec/input_error.h"
#include "store/db_path.h"

namespace rheo::cli {

int merge_command(const MergeArgs& args) {
  check_writable_db_path(args.db_path);
  const auto files = task_store_files(args.db_path);
  if (files.empty()) {
    fmt::print("merge: no task databases in {}\n", task_store_dir(args.db_path));
    return 0;
  }
  MergeCounts total;
  TaskStoreMerger merger(args.db_path);
  for (const auto& file : files) {
    const MergeCounts c = merger.merge(file);
    fmt::print("merge: {}: {} done and {} failed runs copied, {} merged before, {} of points "
               "done already, {} still running\n",
               file, c.done_copied, c.failed_copied, c.already_merged, c.skipped_done,
               c.not_finished);
    total.done_copied += c.done_copied;
    total.failed_copied += c.failed_copied;
    total.already_merged += c.already_merged;
    total.skipped_done += c.skipped_done;
    total.not_finished += c.not_finished;
  }
  fmt::print("merge: {} task databases into {}: {} done and {} failed runs copied\n",
             files.size(), args.db_path, total.done_copied, total.failed_copied);
  return 0;
}

}  // namespace rheo::cli
