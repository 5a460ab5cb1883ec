#pragma once
// The SQLite database of a campaign: its points, their runs, stress series and averages
// (schema and rules in docs/store.md). One ResultsStore is one connection; its calls are
// serialised, so the orchestrator's threads may share it. Every write is one transaction:
// a process killed at any moment leaves either all or none of a call's rows.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/stress_series.h"
#include "spec/dimensionless_point.h"
#include "spec/lammps_settings.h"
#include "store/fit_records.h"
#include "store/query_result.h"
#include "store/run_owner.h"

namespace rheo {

namespace sqlite {
class Connection;
}

struct PointRecord {
  std::string hash;  // canonical hash of `point` (the key: same hash, same point)
  std::string json;  // canonical JSON of `point`
  DimensionlessPoint point;
  LammpsSettings settings;
};

struct RunStart {
  std::string point_hash;
  std::optional<std::int64_t> campaign_id;  // the campaign being run, for the record
  RunOwner owner = RunOwner::current_process();
  std::string workdir;
  std::string tool_version;  // rheo-campaign version
  std::string git_revision;
};

// Averages of one run. finish_run stores it with the series; record_analysis replaces it.
struct PointResult {
  std::optional<double> eta_r;      // -<P_xy> / (eta_f shear_rate)
  std::optional<double> eta_r_err;  // standard error of eta_r
  std::int64_t n_samples = 0;       // samples in the average
  std::optional<double> steady_from_strain;  // start of the averaging window
  std::string quality_flags;        // comma-separated, empty = none
  std::string analysis_json;        // empty = NULL
};

struct RunCompletion {
  std::int64_t steps = 0;      // shear steps done
  double wall_seconds = 0;
  std::string lammps_version;  // "29 Sep 2021 - Update 2"
};

// Points of a campaign by the status of their latest run.
struct StatusCounts {
  std::int64_t pending = 0;    // never run
  std::int64_t running = 0;    // owner alive (or on another host)
  std::int64_t abandoned = 0;  // 'running' but its owner on this host is gone
  std::int64_t done = 0;
  std::int64_t failed = 0;
  std::int64_t total() const { return pending + running + abandoned + done + failed; }
};

class ResultsStore {
 public:
  // Creates the file if missing (never its directory: InputError "--db"), migrates the
  // schema, WAL journal. InputError "--db" also for a file that is no rheo database.
  static ResultsStore open(const std::string& path);
  // The file must exist; nothing is created or migrated; write calls throw logic_error.
  static ResultsStore open_read_only(const std::string& path);
  // `open` for a private working copy that is never read again after a crash (a task's
  // live database, published by snapshots, docs/scaling.md): rollback journal in memory,
  // no syncs, so commits and the close cost no checkpoint or fsync.
  static ResultsStore open_private_copy(const std::string& path);

  ResultsStore(ResultsStore&&) noexcept;
  ResultsStore& operator=(ResultsStore&&) noexcept;
  ~ResultsStore();

  const std::string& path() const;

  // Inserts the campaign, or updates the spec of the one with this name; returns its id.
  std::int64_t upsert_campaign(std::string_view name, std::string_view spec_json);
  std::optional<std::int64_t> find_campaign(std::string_view name) const;

  // Idempotent: known points are linked, not copied (their stored values are kept).
  // Throws if a known hash comes with different JSON.
  void add_points(std::int64_t campaign_id, const std::vector<PointRecord>& points);

  // Hashes of the campaign's points to run, in the order they were added: never run,
  // latest run failed, or latest run 'running' with its owner gone from this host.
  std::vector<std::string> points_to_run(std::int64_t campaign_id) const;

  // Marks the point running for start.owner and returns the run id. Empty when the point
  // is done or running under a live owner (another orchestrator got it first). An
  // abandoned 'running' row of the point is failed ("abandoned: ...") in the same
  // transaction.
  std::optional<std::int64_t> begin_run(const RunStart& start);

  // All samples (strain = shear_rate * time), the point result and status 'done', in one
  // transaction. Throws, leaving the run 'running' with no samples, on a NaN sample, a
  // repeated step or a run that is not running.
  void finish_run(std::int64_t run_id, const StressSeries& series, const PointResult& result,
                  const RunCompletion& completion);
  // Status 'failed' with the error text (LAMMPS's ERROR line, the worker's exit, ...).
  void fail_run(std::int64_t run_id, std::string_view error);
  // Replaces the averages of a done run (re-analysis of its stored series).
  void record_analysis(std::int64_t run_id, const PointResult& result);

  // A fit of the flow curve and its points (fits, fit_points), in one transaction; returns
  // the fit id. Throws on a point hash that is not stored.
  std::int64_t record_fit(const FitRecord& fit);

  // Sets heartbeat_at of a running run to now (the orchestrator calls it every progress
  // interval; status calls a running row stale when it is old, docs/scaling.md). A run
  // that is no longer running is left alone.
  void heartbeat(std::int64_t run_id);

  StressSeries stress_series(std::int64_t run_id) const;
  StatusCounts status_counts(std::int64_t campaign_id) const;
  // One row per campaign: campaign, points, pending, running, abandoned, done, failed.
  QueryResult status_table() const;

  // One read-only statement (see read_only_query.h) on a separate read-only connection.
  QueryResult query(std::string_view sql) const;

 private:
  struct Impl;
  explicit ResultsStore(std::unique_ptr<Impl> impl);
  static ResultsStore open_writable(const std::string& path, bool private_copy);
  std::unique_ptr<Impl> impl_;
};

// The connection ResultsStore::open (private_copy: open_private_copy) writes through:
// the file created if missing, checked, journal mode and syncs set, migrated; the same
// InputError "--db" for a file that is no rheo database. For code that writes the store
// with its own SQL (merge), without a second open of the file.
std::unique_ptr<sqlite::Connection> open_store_connection(const std::string& path,
                                                          bool private_copy = false);

}  // namespace rheo
