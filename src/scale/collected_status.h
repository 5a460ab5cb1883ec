#pragma once
// The truthful state of every point of a main database and its task databases
// (docs/scaling.md): what `status` prints and `array --dry-run` lists.
#include <optional>
#include <string>
#include <vector>

namespace rheo {

struct CollectedPoint {
  std::string campaign;
  std::string point_hash;
  double phi = 0;
  std::int64_t n_particles = 0;
  // pending (never run), running (heartbeat fresh), stale (heartbeat older than the
  // limit, or its orchestrator on this host is gone), done, failed (latest run failed).
  std::string state;
  std::string detail;   // failed: the reason; running/stale: heartbeat age and owner
  std::string source;   // file the state was read from
  std::optional<double> heartbeat_age_seconds;
  std::optional<double> wall_seconds;  // done runs
};

// A task database that could not be read (garbage, another application's file, a newer
// schema): its points are not in the collection.
struct UnreadableStore {
  std::string path;
  std::string reason;
};

// Reads main_db (if it exists) and every MAIN.tasks/task-*.db. Per point: done in any
// file beats running, running beats stale, stale beats failed, failed beats pending.
// A task database that cannot be read is added to `unreadable` and the others are read;
// with no `unreadable` list (and for main_db) the error is thrown.
std::vector<CollectedPoint> collect_points(const std::string& main_db, double stale_minutes,
                                           std::vector<UnreadableStore>* unreadable = nullptr);

std::string format_age(double seconds);  // "42 s", "3.5 min", "2.1 h"

}  // namespace rheo
