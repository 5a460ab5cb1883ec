#include "scale/merge.h"

#include <sqlite3.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "common/input_error.h"
#include "store/db_path.h"
#include "store/results_store.h"
#include "store/schema.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {

std::vector<std::string> columns(sqlite::Connection& db, const std::string& schema,
                                 const std::string& table) {
  auto statement = db.prepare("SELECT name FROM pragma_table_info(?, ?)");
  statement.bind(1, table).bind(2, schema);
  std::vector<std::string> names;
  while (statement.step()) names.push_back(statement.column_text(0));
  return names;
}

// Columns of main.table that task.table has too, minus `except`.
std::vector<std::string> shared_columns(sqlite::Connection& db, const std::string& table,
                                        const std::vector<std::string>& except = {}) {
  const auto in_main = columns(db, "main", table);
  const auto in_task = columns(db, "task", table);
  std::vector<std::string> shared;
  for (const auto& c : in_main)
    if (std::find(in_task.begin(), in_task.end(), c) != in_task.end() &&
        std::find(except.begin(), except.end(), c) == except.end())
      shared.push_back(c);
  return shared;
}

std::string join(const std::vector<std::string>& names, const std::string& prefix = "") {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + prefix + n;
  return out;
}

constexpr const char* kOrigin =
    "r.point_hash || '@' || r.host || ':' || r.pid || ':' || r.started_at";

}  // namespace

// The main database is opened once, by the connection that creates, validates and
// migrates it (a second open re-read its schema, and closing the first checkpointed its WAL).
TaskStoreMerger::TaskStoreMerger(const std::string& main_db)
    : db_(open_store_connection(main_db)) {}

TaskStoreMerger::~TaskStoreMerger() = default;

MergeCounts merge_task_store(const std::string& main_db, const std::string& task_db) {
  return TaskStoreMerger(main_db).merge(task_db);
}

MergeCounts TaskStoreMerger::merge(const std::string& task_db) {
  check_existing_db_path(task_db);  // ATTACH would create a missing file
  sqlite::Connection& db = *db_;
  // Detached on every way out, so that the next file can be attached as `task`.
  struct Detach {
    sqlite::Connection& db;
    ~Detach() { sqlite3_exec(db.handle(), "DETACH DATABASE task", nullptr, nullptr, nullptr); }
  } detach{db};
  // A rheo-campaign database of a known version (read through the attachment: a
  // connection of its own would parse its schema once more).
  try {
    auto attach = db.prepare("ATTACH DATABASE ? AS task");
    attach.bind(1, task_db);  // only read below
    attach.run();
    if (check_compatible(db, "task") == 0)
      throw InputError("--db", task_db, "empty database: no campaign was run into it");
  } catch (const IncompatibleDatabase& e) {
    throw InputError("--db", task_db, e.what());
  } catch (const sqlite::SqliteError& e) {
    const int primary = e.code() & 0xff;
    if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT || primary == SQLITE_CANTOPEN ||
        primary == SQLITE_PERM)
      throw InputError("--db", task_db, e.what());
    throw;
  }
  MergeCounts counts;
  {
    sqlite::Transaction transaction(db);
    db.exec(
        "INSERT INTO main.campaigns (name, spec_json, created_at, updated_at) "
        "SELECT name, spec_json, created_at, updated_at FROM task.campaigns WHERE true "
        "ON CONFLICT (name) DO NOTHING");
    const auto point_columns = shared_columns(db, "points");
    db.exec("INSERT INTO main.points (" + join(point_columns) + ") SELECT " +
            join(point_columns) + " FROM task.points WHERE true "
            "ON CONFLICT (point_hash) DO NOTHING");
    db.exec(
        "INSERT OR IGNORE INTO main.campaign_points (campaign_id, point_hash) "
        "SELECT mc.id, tcp.point_hash FROM task.campaign_points tcp "
        "JOIN task.campaigns tc ON tc.id = tcp.campaign_id "
        "JOIN main.campaigns mc ON mc.name = tc.name ORDER BY tcp.rowid");

    // The task's runs in their order; the campaign id is mapped by name.
    auto run_columns = shared_columns(db, "runs", {"id", "origin", "campaign_id"});
    std::string select_run = "SELECT ";
    for (const auto& c : run_columns) select_run += "r." + c + ", ";
    select_run +=
        "(SELECT mc.id FROM main.campaigns mc JOIN task.campaigns tc ON tc.name = mc.name "
        "WHERE tc.id = r.campaign_id), ";
    select_run += std::string(kOrigin) + " FROM task.runs r WHERE r.id = ?";
    auto insert_run = db.prepare("INSERT INTO main.runs (" + join(run_columns) +
                                 ", campaign_id, origin) " + select_run);
    auto sample_columns = shared_columns(db, "stress_samples", {"run_id"});
    auto insert_samples = db.prepare("INSERT INTO main.stress_samples (run_id, " +
                                     join(sample_columns) + ") SELECT ?, " +
                                     join(sample_columns) +
                                     " FROM task.stress_samples WHERE run_id = ?");
    auto result_columns = shared_columns(db, "point_results", {"run_id"});
    auto insert_result = db.prepare("INSERT INTO main.point_results (run_id, " +
                                    join(result_columns) + ") SELECT ?, " +
                                    join(result_columns) +
                                    " FROM task.point_results WHERE run_id = ?");
    auto known_origin = db.prepare("SELECT 1 FROM main.runs WHERE origin = ?");
    auto done_in_main = db.prepare(
        "SELECT 1 FROM main.runs WHERE point_hash = ? AND status = 'done'");

    auto runs = db.prepare(std::string("SELECT r.id, r.point_hash, r.status, ") + kOrigin +
                           " FROM task.runs r ORDER BY r.id");
    while (runs.step()) {
      const std::int64_t task_run = runs.column_int(0);
      const std::string point = runs.column_text(1);
      const std::string status = runs.column_text(2);
      const std::string origin = runs.column_text(3);
      if (status != "done" && status != "failed") {
        ++counts.not_finished;
        continue;
      }
      known_origin.bind(1, origin);
      const bool known = known_origin.step();
      known_origin.reset();
      if (known) {
        ++counts.already_merged;
        continue;
      }
      done_in_main.bind(1, point);
      const bool done = done_in_main.step();
      done_in_main.reset();
      if (done) {  // never a second done run, nor a failed one after the done one
        ++counts.skipped_done;
        continue;
      }
      insert_run.bind(1, task_run);
      insert_run.run();
      insert_run.reset();
      const std::int64_t main_run = db.last_insert_rowid();
      insert_samples.bind_all(main_run, task_run);
      insert_samples.run();
      insert_samples.reset();
      insert_result.bind_all(main_run, task_run);
      insert_result.run();
      insert_result.reset();
      ++(status == "done" ? counts.done_copied : counts.failed_copied);
    }
    transaction.commit();
  }
  return counts;
}

}  // namespace rheo
