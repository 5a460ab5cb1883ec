#include "store/results_store.h"

#include <sqlite3.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "common/input_error.h"
#include "store/db_path.h"
#include "store/read_only_open.h"
#include "store/read_only_query.h"
#include "store/schema.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {

constexpr int kBusyTimeoutMs = 30000;
#define RHEO_SQL_NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"

// Errors that say the file itself is unusable: the user's --db is wrong (exit 2).
bool bad_database_file(const sqlite::SqliteError& e) {
  const int primary = e.code() & 0xff;
  return primary == SQLITE_NOTADB || primary == SQLITE_CANTOPEN || primary == SQLITE_PERM ||
         primary == SQLITE_READONLY || primary == SQLITE_CORRUPT;
}

enum class PointState { pending, running, abandoned, done, failed };

struct LatestRun {
  std::optional<std::int64_t> run_id;
  std::string status;
  RunOwner owner;
};

PointState classify(const LatestRun& latest) {
  if (!latest.run_id || latest.status == "pending") return PointState::pending;
  if (latest.status == "done") return PointState::done;
  if (latest.status == "failed") return PointState::failed;
  // 'running': only a process on this host that is gone is known to have abandoned it.
  const auto alive = owner_alive(latest.owner);
  return alive.has_value() && !*alive ? PointState::abandoned : PointState::running;
}

// Columns 1..4 of `statement` from `first`: id, status, host, pid, process_start.
LatestRun read_latest(const sqlite::Statement& statement, int first) {
  LatestRun latest;
  latest.run_id = statement.column_optional_int(first);
  if (!latest.run_id) return latest;
  latest.status = statement.column_text(first + 1);
  latest.owner.host = statement.column_text(first + 2);
  latest.owner.pid = statement.column_int(first + 3);
  latest.owner.process_start = statement.column_text(first + 4);
  return latest;
}

std::string describe(const RunOwner& owner) {
  return "pid " + std::to_string(owner.pid) + " on " + owner.host;
}

}  // namespace

struct ResultsStore::Impl {
  Impl(std::string path_in, std::unique_ptr<sqlite::Connection> open, bool read_only_in)
      : path(std::move(path_in)), read_only(read_only_in), connection(std::move(open)),
        db(*connection) {}

  void require_writable(const char* call) const {
    if (read_only) {
      throw std::logic_error(std::string(call) + ": " + path + " is open read-only");
    }
  }

  std::vector<std::pair<std::string, LatestRun>> latest_runs(std::int64_t campaign_id) {
    auto statement = db.prepare(R"sql(
      SELECT cp.point_hash, r.id, r.status, r.host, r.pid, r.process_start
      FROM campaign_points cp
      LEFT JOIN runs r ON r.id = (SELECT MAX(id) FROM runs WHERE point_hash = cp.point_hash)
      WHERE cp.campaign_id = ?
      ORDER BY cp.rowid)sql");
    statement.bind(1, campaign_id);
    std::vector<std::pair<std::string, LatestRun>> rows;
    while (statement.step()) rows.emplace_back(statement.column_text(0), read_latest(statement, 1));
    return rows;
  }

  StatusCounts counts(std::int64_t campaign_id) {
    StatusCounts counts;
    for (const auto& [hash, latest] : latest_runs(campaign_id)) {
      switch (classify(latest)) {
        case PointState::pending: ++counts.pending; break;
        case PointState::running: ++counts.running; break;
        case PointState::abandoned: ++counts.abandoned; break;
        case PointState::done: ++counts.done; break;
        case PointState::failed: ++counts.failed; break;
      }
    }
    return counts;
  }

  std::string path;
  bool read_only;
  std::unique_ptr<sqlite::Connection> connection;
  sqlite::Connection& db;
  std::mutex mutex;
};

ResultsStore::ResultsStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ResultsStore::ResultsStore(ResultsStore&&) noexcept = default;
ResultsStore& ResultsStore::operator=(ResultsStore&&) noexcept = default;
ResultsStore::~ResultsStore() = default;

ResultsStore ResultsStore::open(const std::string& path) { return open_writable(path, false); }

ResultsStore ResultsStore::open_private_copy(const std::string& path) {
  return open_writable(path, true);
}

ResultsStore ResultsStore::open_writable(const std::string& path, bool private_copy) {
  return ResultsStore(
      std::make_unique<Impl>(path, open_store_connection(path, private_copy), false));
}

std::unique_ptr<sqlite::Connection> open_store_connection(const std::string& path,
                                                          bool private_copy) {
  check_writable_db_path(path);
  try {
    auto connection = std::make_unique<sqlite::Connection>(
        path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    sqlite::Connection& db = *connection;
    // Before anything reads: another process may be creating or migrating the same file.
    sqlite3_busy_timeout(db.handle(), kBusyTimeoutMs);
    // sqlite opens a file it may not write read-only, without saying so.
    if (sqlite3_db_readonly(db.handle(), "main") == 1) {
      throw InputError("--db", path, "cannot be written (a read-only file or file system)");
    }
    check_compatible(db);  // before anything writes to a file that may not be ours
    if (private_copy) {
      sqlite::set_journal_mode(db, "MEMORY", kBusyTimeoutMs);
      db.exec("PRAGMA synchronous = OFF; PRAGMA foreign_keys = ON");
    } else {
      // WAL: readers (status, query) never block the orchestrator. NORMAL sync in WAL
      // mode survives a killed process; only a power loss can drop the last commits.
      sqlite::set_journal_mode(db, "WAL", kBusyTimeoutMs);
      db.exec("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON");
    }
    migrate(db);  // checks again and migrates under the write lock
    return connection;
  } catch (const IncompatibleDatabase& e) {
    throw InputError("--db", path, e.what());
  } catch (const sqlite::SqliteError& e) {
    if (bad_database_file(e)) throw InputError("--db", path, e.what());
    throw;
  }
}

ResultsStore ResultsStore::open_read_only(const std::string& path) {
  try {
    auto impl = std::make_unique<Impl>(path, open_read_only_connection(path), true);
    check_compatible(impl->db);
    if (impl->db.scalar_int("PRAGMA user_version") == 0) {
      throw InputError("--db", path, "empty database: no campaign was run into it");
    }
    return ResultsStore(std::move(impl));
  } catch (const IncompatibleDatabase& e) {
    throw InputError("--db", path, e.what());
  } catch (const sqlite::SqliteError& e) {
    if (bad_database_file(e)) throw InputError("--db", path, e.what());
    throw;
  }
}

const std::string& ResultsStore::path() const { return impl_->path; }

std::int64_t ResultsStore::upsert_campaign(std::string_view name, std::string_view spec_json) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("upsert_campaign");
  if (name.empty()) throw std::invalid_argument("upsert_campaign: empty campaign name");
  auto statement = impl_->db.prepare(
      "INSERT INTO campaigns (name, spec_json, created_at, updated_at) "
      "VALUES (?, ?, " RHEO_SQL_NOW ", " RHEO_SQL_NOW ") "
      "ON CONFLICT (name) DO UPDATE SET spec_json = excluded.spec_json, "
      "updated_at = excluded.updated_at RETURNING id");
  statement.bind(1, name).bind(2, spec_json);
  if (!statement.step()) throw std::runtime_error("upsert_campaign: no id returned");
  const std::int64_t id = statement.column_int(0);
  statement.run();
  return id;
}

std::optional<std::int64_t> ResultsStore::find_campaign(std::string_view name) const {
  std::lock_guard lock(impl_->mutex);
  auto statement = impl_->db.prepare("SELECT id FROM campaigns WHERE name = ?");
  statement.bind(1, name);
  if (!statement.step()) return std::nullopt;
  return statement.column_int(0);
}

void ResultsStore::add_points(std::int64_t campaign_id, const std::vector<PointRecord>& points) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("add_points");
  sqlite::Connection& db = impl_->db;
  sqlite::Transaction transaction(db);
  {
    auto campaign = db.prepare("SELECT 1 FROM campaigns WHERE id = ?");
    campaign.bind(1, campaign_id);
    if (!campaign.step()) {
      throw std::runtime_error("add_points: no campaign with id " + std::to_string(campaign_id));
    }
  }
  auto insert = db.prepare(R"sql(
    INSERT INTO points (
      point_hash, point_json, replica, a_over_L, stiffness_number, stokes_number, mu, phi,
      strain, size_ratio, kt_over_kn, h_min, h_cut, timestep, seed,
      realised_a_over_L, n_particles, n_large, n_small, radius_small, radius_large, density,
      box_length, shear_rate, fluid_viscosity, drag_coefficient, drag_scale_large, k_n, k_t,
      lammps_timestep, create_steps, run_steps, thermo_every, seed_large, seed_small,
      created_at)
    VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?,
            ?, ?, ?, ?, ?, ?, ?, ?, )sql" RHEO_SQL_NOW R"sql()
    ON CONFLICT (point_hash) DO NOTHING)sql");
  auto stored_json = db.prepare("SELECT point_json FROM points WHERE point_hash = ?");
  auto link = db.prepare(
      "INSERT OR IGNORE INTO campaign_points (campaign_id, point_hash) VALUES (?, ?)");
  for (const PointRecord& record : points) {
    if (record.hash.empty()) throw std::invalid_argument("add_points: point with empty hash");
    const DimensionlessPoint& p = record.point;
    const LammpsSettings& s = record.settings;
    insert.bind_all(record.hash, record.json, p.replica, p.a_over_L, p.stiffness_number,
                    p.stokes_number, p.mu, p.phi, p.strain, p.size_ratio, p.kt_over_kn,
                    p.h_min, p.h_cut, p.timestep, p.seed,
                    s.realised_a_over_L, s.n_large + s.n_small, s.n_large, s.n_small,
                    s.radius_small, s.radius_large, s.density, s.box_length, s.shear_rate,
                    s.fluid_viscosity, s.drag_coefficient, s.drag_scale_large, s.k_n, s.k_t,
                    s.timestep, s.create_steps, s.run_steps, s.thermo_every, s.seed_large,
                    s.seed_small);
    insert.run();
    insert.reset();
    if (sqlite3_changes(db.handle()) == 0) {
      stored_json.bind(1, record.hash);
      stored_json.step();
      const std::string json = stored_json.column_text(0);
      stored_json.reset();
      if (json != record.json) {
        throw std::runtime_error("add_points: point " + record.hash +
                                 " is stored with different JSON: " + json + " vs " +
                                 record.json);
      }
    }
    link.bind_all(campaign_id, record.hash);
    link.run();
    link.reset();
  }
  transaction.commit();
}

std::vector<std::string> ResultsStore::points_to_run(std::int64_t campaign_id) const {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::string> hashes;
  for (const auto& [hash, latest] : impl_->latest_runs(campaign_id)) {
    const PointState state = classify(latest);
    if (state == PointState::pending || state == PointState::failed ||
        state == PointState::abandoned) {
      hashes.push_back(hash);
    }
  }
  return hashes;
}

std::optional<std::int64_t> ResultsStore::begin_run(const RunStart& start) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("begin_run");
  sqlite::Connection& db = impl_->db;
  sqlite::Transaction transaction(db);
  {
    auto point = db.prepare("SELECT 1 FROM points WHERE point_hash = ?");
    point.bind(1, start.point_hash);
    if (!point.step()) throw std::runtime_error("begin_run: unknown point " + start.point_hash);
  }
  auto latest_query = db.prepare(
      "SELECT id, status, host, pid, process_start FROM runs WHERE point_hash = ? "
      "ORDER BY id DESC LIMIT 1");
  latest_query.bind(1, start.point_hash);
  const LatestRun latest =
      latest_query.step() ? read_latest(latest_query, 0) : LatestRun{};
  switch (classify(latest)) {
    case PointState::done:
    case PointState::running:
      return std::nullopt;
    case PointState::abandoned: {
      auto abandon = db.prepare(
          "UPDATE runs SET status = 'failed', error = ?, ended_at = " RHEO_SQL_NOW
          " WHERE id = ?");
      abandon.bind(1, "abandoned: its orchestrator (" + describe(latest.owner) +
                          ") ended before the run did; rerun by " + describe(start.owner))
          .bind(2, *latest.run_id);
      abandon.run();
      break;
    }
    case PointState::pending:
    case PointState::failed:
      break;
  }
  auto insert = db.prepare(
      "INSERT INTO runs (point_hash, campaign_id, status, tool_version, git_revision, host, "
      "pid, process_start, started_at, workdir) "
      "VALUES (?, ?, 'running', ?, ?, ?, ?, ?, " RHEO_SQL_NOW ", ?)");
  insert.bind_all(start.point_hash, start.campaign_id, start.tool_version, start.git_revision,
                  start.owner.host, start.owner.pid, start.owner.process_start, start.workdir);
  insert.run();
  const std::int64_t run_id = db.last_insert_rowid();
  transaction.commit();
  return run_id;
}

void ResultsStore::finish_run(std::int64_t run_id, const StressSeries& series,
                              const PointResult& result, const RunCompletion& completion) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("finish_run");
  sqlite::Connection& db = impl_->db;
  const std::string context = "finish_run(run " + std::to_string(run_id) + ")";
  sqlite::Transaction transaction(db);

  auto run = db.prepare(
      "SELECT r.status, r.point_hash, p.shear_rate FROM runs r "
      "JOIN points p ON p.point_hash = r.point_hash WHERE r.id = ?");
  run.bind(1, run_id);
  if (!run.step()) throw std::runtime_error(context + ": no such run");
  const std::string status = run.column_text(0);
  const std::string point_hash = run.column_text(1);
  const double shear_rate = run.column_double(2);
  if (status != "running") {
    throw std::runtime_error(context + ": the run is " + status + ", not running");
  }

  auto sample = db.prepare(
      "INSERT INTO stress_samples (run_id, step, time, strain, pxx, pyy, pzz, pxy, pxz, pyz, "
      "shear_rate, volume_fraction) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (std::size_t k = 0; k < series.samples.size(); ++k) {
    const StressSample& s = series.samples[k];
    try {
      // fix rheo/control's outputs where the run has them (NULL otherwise).
      const auto control_output = [](double x) {
        return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
      };
      sample.bind_all(run_id, s.step, s.time, sample_strain(s, shear_rate), s.pressure[0],
                      s.pressure[1], s.pressure[2], s.pressure[3], s.pressure[4],
                      s.pressure[5], control_output(s.shear_rate),
                      control_output(s.volume_fraction));
      sample.run();
      sample.reset();
    } catch (const sqlite::SqliteError& e) {
      throw std::runtime_error(context + ": sample " + std::to_string(k) + " (step " +
                               std::to_string(s.step) + "): " + e.what() +
                               "; nothing of the run was stored");
    }
  }

  auto averages = db.prepare(
      "INSERT INTO point_results (run_id, point_hash, eta_r, eta_r_err, n_samples, "
      "steady_from_strain, quality_flags, analysis_json, analysed_at) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, NULLIF(?, ''), " RHEO_SQL_NOW ")");
  averages.bind_all(run_id, point_hash, result.eta_r, result.eta_r_err, result.n_samples,
                    result.steady_from_strain, result.quality_flags, result.analysis_json);
  averages.run();

  auto done = db.prepare(
      "UPDATE runs SET status = 'done', error = NULL, ended_at = " RHEO_SQL_NOW
      ", wall_seconds = ?, steps = ?, lammps_version = ? WHERE id = ?");
  done.bind_all(completion.wall_seconds, completion.steps, completion.lammps_version, run_id);
  done.run();
  transaction.commit();
}

void ResultsStore::fail_run(std::int64_t run_id, std::string_view error) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("fail_run");
  sqlite::Connection& db = impl_->db;
  sqlite::Transaction transaction(db);
  auto update = db.prepare(
      "UPDATE runs SET status = 'failed', error = ?, ended_at = " RHEO_SQL_NOW ", "
      "wall_seconds = (julianday('now') - julianday(started_at)) * 86400 "
      "WHERE id = ? AND status = 'running'");
  update.bind(1, error.empty() ? std::string_view("(no error text)") : error).bind(2, run_id);
  update.run();
  if (sqlite3_changes(db.handle()) == 0) {
    auto status = db.prepare("SELECT status FROM runs WHERE id = ?");
    status.bind(1, run_id);
    const std::string what = status.step() ? "is " + status.column_text(0) + ", not running"
                                           : "does not exist";
    throw std::runtime_error("fail_run: run " + std::to_string(run_id) + " " + what);
  }
  transaction.commit();
}

void ResultsStore::record_analysis(std::int64_t run_id, const PointResult& result) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("record_analysis");
  sqlite::Connection& db = impl_->db;
  sqlite::Transaction transaction(db);
  auto run = db.prepare("SELECT status, point_hash FROM runs WHERE id = ?");
  run.bind(1, run_id);
  if (!run.step() || run.column_text(0) != "done") {
    throw std::runtime_error("record_analysis: run " + std::to_string(run_id) +
                             " is not a done run");
  }
  const std::string point_hash = run.column_text(1);
  auto upsert = db.prepare(
      "INSERT INTO point_results (run_id, point_hash, eta_r, eta_r_err, n_samples, "
      "steady_from_strain, quality_flags, analysis_json, analysed_at) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, NULLIF(?, ''), " RHEO_SQL_NOW ") "
      "ON CONFLICT (run_id) DO UPDATE SET eta_r = excluded.eta_r, "
      "eta_r_err = excluded.eta_r_err, n_samples = excluded.n_samples, "
      "steady_from_strain = excluded.steady_from_strain, "
      "quality_flags = excluded.quality_flags, analysis_json = excluded.analysis_json, "
      "analysed_at = excluded.analysed_at");
  upsert.bind_all(run_id, point_hash, result.eta_r, result.eta_r_err, result.n_samples,
                  result.steady_from_strain, result.quality_flags, result.analysis_json);
  upsert.run();
  transaction.commit();
}

std::int64_t ResultsStore::record_fit(const FitRecord& fit) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("record_fit");
  sqlite::Transaction transaction(impl_->db);
  const std::int64_t fit_id = insert_fit_record(impl_->db, fit);
  transaction.commit();
  return fit_id;
}

void ResultsStore::heartbeat(std::int64_t run_id) {
  std::lock_guard lock(impl_->mutex);
  impl_->require_writable("heartbeat");
  auto update = impl_->db.prepare(
      "UPDATE runs SET heartbeat_at = " RHEO_SQL_NOW " WHERE id = ? AND status = 'running'");
  update.bind(1, run_id);
  update.run();
}

StressSeries ResultsStore::stress_series(std::int64_t run_id) const {
  std::lock_guard lock(impl_->mutex);
  auto statement = impl_->db.prepare(
      "SELECT step, time, pxx, pyy, pzz, pxy, pxz, pyz, strain, shear_rate, volume_fraction "
      "FROM stress_samples WHERE run_id = ? ORDER BY step");
  statement.bind(1, run_id);
  StressSeries series;
  while (statement.step()) {
    StressSample sample;
    sample.step = statement.column_int(0);
    sample.time = statement.column_double(1);
    for (int c = 0; c < 6; ++c) sample.pressure[c] = statement.column_double(2 + c);
    // A run under fix rheo/control: its rate, phi and accumulated strain (else NaN).
    const auto rate = statement.column_optional_double(9);
    const auto phi = statement.column_optional_double(10);
    if (rate || phi) sample.strain = statement.column_double(8);
    if (rate) sample.shear_rate = *rate;
    if (phi) sample.volume_fraction = *phi;
    series.samples.push_back(sample);
  }
  return series;
}

StatusCounts ResultsStore::status_counts(std::int64_t campaign_id) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counts(campaign_id);
}

QueryResult ResultsStore::status_table() const {
  std::lock_guard lock(impl_->mutex);
  QueryResult table;
  table.columns = {"campaign", "points", "pending", "running", "abandoned", "done", "failed"};
  auto campaigns = impl_->db.prepare("SELECT id, name FROM campaigns ORDER BY name");
  while (campaigns.step()) {
    const StatusCounts c = impl_->counts(campaigns.column_int(0));
    table.rows.push_back({campaigns.column_text(1), c.total(), c.pending, c.running,
                          c.abandoned, c.done, c.failed});
  }
  return table;
}

QueryResult ResultsStore::query(std::string_view sql) const {
  return run_read_only_query(impl_->path, sql);
}

}  // namespace rheo
