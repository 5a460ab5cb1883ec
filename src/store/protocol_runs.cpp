#include "store/protocol_runs.h"

namespace rheo {
namespace {

// A SQL string literal: hashes come from the store, but are quoted all the same.
std::string quoted_hash(const std::string& hash) {
  std::string quoted = "'";
  for (char c : hash) quoted += (c == '\'' ? std::string("''") : std::string(1, c));
  return quoted + "'";
}

}  // namespace

std::map<std::string, StoredProtocolRun> stored_protocol_runs(
    const ResultsStore& store, const std::vector<std::string>& hashes) {
  std::map<std::string, StoredProtocolRun> runs;
  if (hashes.empty()) return runs;
  std::string list;
  for (const auto& h : hashes) list += (list.empty() ? "" : ", ") + quoted_hash(h);
  // The latest done run of each point (a point has at most one; the max is a guard).
  const auto result = store.query(
      "SELECT p.point_hash, max(r.id), p.point_json FROM points p "
      "JOIN runs r ON r.point_hash = p.point_hash AND r.status = 'done' "
      "WHERE p.point_hash IN (" + list + ") GROUP BY p.point_hash");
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
                                  quoted_hash(hash));
  if (result.rows.empty()) return std::nullopt;
  return text_value(result.rows.front()[0]).value_or("{}");
}

}  // namespace rheo
