#include "store/protocol_runs.h"

#include "store/sql_literal.h"

namespace rheo {

std::map<std::string, StoredProtocolRun> stored_protocol_runs(
    const ResultsStore& store, const std::vector<std::string>& hashes) {
  std::map<std::string, StoredProtocolRun> runs;
  if (hashes.empty()) return runs;
  // The latest done run of each point (a point has at most one; the max is a guard). The
  // hashes come from the store, but are quoted all the same.
  const auto result = store.query(
      "SELECT p.point_hash, max(r.id), p.point_json FROM points p "
      "JOIN runs r ON r.point_hash = p.point_hash AND r.status = 'done' "
      "WHERE p.point_hash IN (" + sql_quoted_list(hashes) + ") GROUP BY p.point_hash");
  for (const auto& row : result.rows) {
    StoredProtocolRun run;
    run.run_id = static_cast<std::int64_t>(number_value(row[1]));
    run.point_json = text_value(row[2]).value_or("{}");
    runs[text_value(row[0]).value_or("")] = run;
  }
  return runs;
}

std::optional<std::string> stored_point_json(const ResultsStore& store, const std::string& hash) {
  const auto result = store.query("SELECT point_json FROM points WHERE point_hash = " +
                                  sql_quote(hash));
  if (result.rows.empty()) return std::nullopt;
  return text_value(result.rows.front()[0]).value_or("{}");
}

}  // namespace rheo
