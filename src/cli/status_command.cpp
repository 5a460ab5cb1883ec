// `rheo-campaign status --db PATH [--campaign NAME] [--stale-minutes M]`: points per
// status, read from the database and from the task databases of its array jobs
// (PATH.tasks/task-*.db, docs/scaling.md), so that a running array shows truthfully:
// pending / running (heartbeat age) / stale (heartbeat lost) / done / failed (reason).
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <optional>

#include "cli/commands.h"
#include "scale/collected_status.h"
#include "scale/task_store.h"
#include "store/db_path.h"
#include "store/read_only_query.h"
#include "store/results_store.h"
#include "store/row_format.h"

namespace rheo::cli {

int status_command(const StatusArgs& args) {
  // Before the first merge of an array, only its task databases may exist.
  const auto task_files = task_store_files(args.db_path);
  std::error_code ec;
  const bool main_exists = std::filesystem::exists(args.db_path, ec);
  if (!main_exists && task_files.empty()) check_existing_db_path(args.db_path);
  std::optional<ResultsStore> store;
  if (main_exists) store = ResultsStore::open_read_only(args.db_path);
  std::vector<UnreadableStore> unreadable;
  const auto points = collect_points(args.db_path, args.stale_minutes, &unreadable);

  QueryResult table;
  table.columns = {"campaign", "points", "pending", "running", "stale", "done", "failed"};
  std::map<std::string, std::map<std::string, std::int64_t>> counts;
  std::vector<std::string> campaigns;
  for (const auto& p : points) {
    if (!args.campaign.empty() && p.campaign != args.campaign) continue;
    if (!counts.count(p.campaign)) campaigns.push_back(p.campaign);
    ++counts[p.campaign][p.state];
    ++counts[p.campaign]["points"];
  }
  for (const auto& c : campaigns) {
    auto& n = counts[c];
    table.rows.push_back({c, n["points"], n["pending"], n["running"], n["stale"], n["done"],
                          n["failed"]});
  }
  fmt::print("{}", format_rows(table, "table"));
  if (!task_files.empty())
    fmt::print("(with {} task database(s) in {}; `rheo-campaign merge --db {}` collects them)\n",
               task_files.size(), task_store_dir(args.db_path), args.db_path);

  auto list = [&](const char* state, const char* title, const char* detail_column) {
    QueryResult rows;
    rows.columns = {"campaign", "point_hash", "phi", detail_column, "where"};
    for (const auto& p : points)
      if (p.state == state && (args.campaign.empty() || p.campaign == args.campaign))
        rows.rows.push_back({p.campaign, p.point_hash, p.phi, p.detail, p.source});
    if (!rows.rows.empty()) fmt::print("\n{}:\n{}", title, format_rows(rows, "table"));
  };
  list("running", "running points", "heartbeat");
  list("stale", "stale points (rerun them: the same run or array again)", "why");
  list("failed", "failed points", "error");

  // The campaign name is matched by SQLite as a bound-free literal: quote it safely.
  std::string campaign_filter;
  if (!args.campaign.empty()) {
    std::string quoted;
    for (char c : args.campaign) quoted += (c == '\'' ? std::string("''") : std::string(1, c));
    campaign_filter = " AND campaign = '" + quoted + "'";
  }
  if (store) {
    const auto flagged = store->query(
        "SELECT campaign, point_hash, phi, eta_r, quality_flags FROM results "
        "WHERE status = 'done' AND quality_flags IS NOT NULL AND quality_flags != ''" +
        campaign_filter + " ORDER BY campaign, phi");
    if (!flagged.rows.empty())
      fmt::print("\nflagged points:\n{}", format_rows(flagged, "table"));
  }
  // Their points are missing from the counts above: said last, where it is seen; exit 1.
  if (unreadable.empty()) return 0;
  fmt::print("\nunreadable task databases (their points are not counted above):\n");
  for (const auto& u : unreadable) fmt::print("  {}: {}\n", u.path, u.reason);
  return 1;
}

}  // namespace rheo::cli
