// `rheo-campaign merge --db MAIN`: copies the finished runs of every task database of MAIN
// (MAIN.tasks/task-*.db, written by array tasks) into MAIN, one transaction per file;
// idempotent (docs/scaling.md).
#include <fmt/format.h>

#include <string>
#include <vector>

#include "cli/commands.h"
#include "scale/merge.h"
#include "scale/task_store.h"
#include "common/input_error.h"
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
  std::vector<std::string> not_merged;
  for (const auto& file : files) {
    MergeCounts c;
    try {
      c = merger.merge(file);
    } catch (const std::exception& e) {  // one transaction per file: nothing of it is copied
      fmt::print(stderr, "merge: {}: not merged: {}\n", file, e.what());
      not_merged.push_back(file);
      continue;
    }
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
             files.size() - not_merged.size(), args.db_path, total.done_copied,
             total.failed_copied);
  if (not_merged.empty()) return 0;
  // The others are merged; exit 1 so that a script sees the ones that are not.
  fmt::print(stderr, "merge: {} task database(s) not merged:", not_merged.size());
  for (const auto& file : not_merged) fmt::print(stderr, " {}", file);
  fmt::print(stderr, "\n");
  return 1;
}

}  // namespace rheo::cli
