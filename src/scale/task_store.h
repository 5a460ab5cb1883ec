#pragma once
// Task databases of a campaign run as many tasks (Slurm array, `run --task i --of T
// --task-store`): docs/scaling.md. Task i of the main database MAIN writes only
// MAIN.tasks/task-<i>.db, and it writes that file as a whole: the live database is on the
// local disk ($TMPDIR) and a consistent snapshot of it is renamed over the shared file
// after every change, so the shared file system never sees SQLite locking or a WAL.
#include <string>
#include <vector>

namespace rheo {

std::string task_store_dir(const std::string& main_db);                // MAIN.tasks
std::string task_store_path(const std::string& main_db, int task);     // .../task-<i>.db
// Existing task-*.db files of MAIN.tasks (not the .partial ones), sorted by name.
std::vector<std::string> task_store_files(const std::string& main_db);

// Hashes of the points with a done run in the database at `path`; empty if the file is
// missing. Read-only, throws on a file that is no rheo-campaign database.
std::vector<std::string> done_point_hashes(const std::string& path);

// Publishing the live database as the task database: scale/snapshot_publisher.h.

}  // namespace rheo
