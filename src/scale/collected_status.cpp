#include "scale/collected_status.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <filesystem>
#include <map>

#include "scale/task_store.h"
#include "store/read_only_open.h"
#include "store/run_owner.h"
#include "store/schema.h"
#include "store/sqlite_connection.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

int rank(const std::string& state) {
  if (state == "done") return 5;
  if (state == "running") return 4;
  if (state == "stale") return 3;
  if (state == "failed") return 2;
  return 1;  // pending
}

bool has_column(sqlite::Connection& db, const char* table, const char* column) {
  auto statement = db.prepare("SELECT 1 FROM pragma_table_info(?) WHERE name = ?");
  statement.bind(1, table).bind(2, column);
  return statement.step();
}

using PointKey = std::pair<std::string, std::string>;  // campaign, point hash

// The points of one file, each with its state there.
std::vector<CollectedPoint> read_file(const std::string& path, double stale_minutes) {
  std::vector<CollectedPoint> points;
  const auto connection = open_read_only_connection(path);
  sqlite::Connection& db = *connection;
  if (check_compatible(db) == 0) return points;
  const std::string beat = has_column(db, "runs", "heartbeat_at")
                               ? "COALESCE(r.heartbeat_at, r.started_at)"
                               : "r.started_at";
  auto statement = db.prepare(
      "SELECT c.name, p.point_hash, p.phi, p.n_particles, r.status, r.error, r.host, r.pid, "
      "r.process_start, (julianday('now') - julianday(" + beat + ")) * 86400, "
      "r.wall_seconds "
      "FROM campaign_points cp JOIN campaigns c ON c.id = cp.campaign_id "
      "JOIN points p ON p.point_hash = cp.point_hash "
      "LEFT JOIN runs r ON r.id = (SELECT MAX(id) FROM runs WHERE point_hash = cp.point_hash) "
      "ORDER BY c.name, cp.rowid");
  const std::string source = fs::path(path).filename().string();
  while (statement.step()) {
    CollectedPoint point;
    point.campaign = statement.column_text(0);
    point.point_hash = statement.column_text(1);
    point.phi = statement.column_double(2);
    point.n_particles = statement.column_int(3);
    point.source = source;
    const std::string status = statement.is_null(4) ? "" : statement.column_text(4);
    if (status.empty() || status == "pending") {
      point.state = "pending";
    } else if (status == "done") {
      point.state = "done";
      point.wall_seconds = statement.column_optional_double(10);
    } else if (status == "failed") {
      point.state = "failed";
      point.detail = statement.column_text(5);
    } else {
      RunOwner owner{statement.column_text(6), statement.column_int(7),
                     statement.column_text(8)};
      const double age = statement.column_double(9);
      point.heartbeat_age_seconds = age;
      const auto alive = owner_alive(owner);
      if (alive && !*alive) {
        point.state = "stale";
        point.detail = fmt::format("its orchestrator (pid {} on {}) is gone", owner.pid,
                                   owner.host);
      } else if (age > stale_minutes * 60) {
        point.state = "stale";
        point.detail = fmt::format("heartbeat {} old (limit {:g} min), pid {} on {}",
                                   format_age(age), stale_minutes, owner.pid, owner.host);
      } else {
        point.state = "running";
        point.detail = fmt::format("heartbeat {} ago, pid {} on {}", format_age(age),
                                   owner.pid, owner.host);
      }
    }
    points.push_back(std::move(point));
  }
  return points;
}

// Adds the points of one file: per point, the best-informed state wins.
void add_file_points(std::vector<CollectedPoint> file_points,
                     std::map<PointKey, CollectedPoint>& points, std::vector<PointKey>& order) {
  for (auto& point : file_points) {
    const auto key = std::make_pair(point.campaign, point.point_hash);
    auto found = points.find(key);
    if (found == points.end()) {
      order.push_back(key);
      points.emplace(key, std::move(point));
    } else if (rank(point.state) > rank(found->second.state)) {
      found->second = std::move(point);
    }
  }
}

}  // namespace

std::string format_age(double seconds) {
  if (seconds < 120) return fmt::format("{:.0f} s", seconds);
  if (seconds < 7200) return fmt::format("{:.1f} min", seconds / 60);
  return fmt::format("{:.1f} h", seconds / 3600);
}

std::vector<CollectedPoint> collect_points(const std::string& main_db, double stale_minutes,
                                           std::vector<UnreadableStore>* unreadable) {
  std::map<PointKey, CollectedPoint> points;
  std::vector<PointKey> order;
  std::error_code ec;
  if (fs::exists(main_db, ec)) add_file_points(read_file(main_db, stale_minutes), points, order);
  for (const auto& file : task_store_files(main_db)) {
    std::vector<CollectedPoint> file_points;
    try {
      file_points = read_file(file, stale_minutes);
    } catch (const std::exception& e) {  // sqlite, schema and path errors
      if (!unreadable) throw;
      unreadable->push_back({file, e.what()});
      continue;
    }
    add_file_points(std::move(file_points), points, order);
  }
  std::vector<CollectedPoint> out;
  for (const auto& key : order) out.push_back(points.at(key));
  return out;
}

}  // namespace rheo
