// `rheo-campaign status --db PATH [--campaign NAME]`: points per status, and why the failed
// ones failed.
#include <fmt/format.h>

#include "cli/commands.h"
#include "store/db_path.h"
#include "store/read_only_query.h"
#include "store/results_store.h"
#include "store/row_format.h"

namespace rheo::cli {

int status_command(const StatusArgs& args) {
  check_existing_db_path(args.db_path);
  const auto store = ResultsStore::open_read_only(args.db_path);
  fmt::print("{}", format_rows(store.status_table(), "table"));
  // The campaign name is matched by SQLite as a bound-free literal: quote it safely.
  std::string campaign_filter;
  if (!args.campaign.empty()) {
    std::string quoted;
    for (char c : args.campaign) quoted += (c == '\'' ? std::string("''") : std::string(1, c));
    campaign_filter = " AND campaign = '" + quoted + "'";
  }
  const auto failed = store.query(
      "SELECT campaign, point_hash, phi, error FROM results WHERE status = 'failed'" +
      campaign_filter + " ORDER BY campaign, phi");
  if (!failed.rows.empty()) fmt::print("\nfailed points:\n{}", format_rows(failed, "table"));
  const auto flagged = store.query(
      "SELECT campaign, point_hash, phi, eta_r, quality_flags FROM results "
      "WHERE status = 'done' AND quality_flags IS NOT NULL AND quality_flags != ''" +
      campaign_filter + " ORDER BY campaign, phi");
  if (!flagged.rows.empty()) fmt::print("\nflagged points:\n{}", format_rows(flagged, "table"));
  return 0;
}

}  // namespace rheo::cli
