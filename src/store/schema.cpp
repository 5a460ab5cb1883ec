#include "store/schema.h"

#include <sqlite3.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "store/sqlite_connection.h"

namespace rheo {
namespace {

// Version 1. Timestamps are UTC ISO-8601 text ("2026-12-13T01:00:00.123Z").
constexpr std::string_view kSchemaV1Head = R"sql(
CREATE TABLE campaigns (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL UNIQUE,
  spec_json   TEXT NOT NULL,          -- the spec as last run under this name
  created_at  TEXT NOT NULL,
  updated_at  TEXT NOT NULL
);

-- One row per distinct dimensionless point (replica included), shared by every campaign
-- that contains it: a second spec with the same point reuses its runs.
CREATE TABLE points (
  point_hash        TEXT PRIMARY KEY,  -- canonical hash of the dimensionless point
  point_json        TEXT NOT NULL,     -- canonical JSON of the same point
  replica           INTEGER NOT NULL,
  -- the dimensionless point (spec keys)
  a_over_L          REAL NOT NULL,
  stiffness_number  REAL NOT NULL,
  stokes_number     REAL NOT NULL,
  mu                REAL NOT NULL,
  phi               REAL NOT NULL,
  strain            REAL NOT NULL,
  size_ratio        REAL NOT NULL,
  kt_over_kn        REAL NOT NULL,
  h_min             REAL NOT NULL,
  h_cut             REAL NOT NULL,
  timestep          REAL,              -- NULL: "auto"
  seed              INTEGER NOT NULL,
  -- the LAMMPS quantities realising it (a = 1, rho = 1, k_n = 1e4)
  realised_a_over_L REAL NOT NULL,
  n_particles       INTEGER NOT NULL,
  n_large           INTEGER NOT NULL,  -- LAMMPS type 1
  n_small           INTEGER NOT NULL,  -- LAMMPS type 2
  radius_small      REAL NOT NULL,
  radius_large      REAL NOT NULL,
  density           REAL NOT NULL,
  box_length        REAL NOT NULL,
  shear_rate        REAL NOT NULL,
  fluid_viscosity   REAL NOT NULL,
  drag_coefficient  REAL NOT NULL,     -- 6 pi eta_f a
  drag_scale_large  REAL NOT NULL,
  k_n               REAL NOT NULL,
  k_t               REAL NOT NULL,
  lammps_timestep   REAL NOT NULL,     -- the timestep used (the spec's or the automatic one)
  create_steps      INTEGER NOT NULL,
  run_steps         INTEGER NOT NULL,
  thermo_every      INTEGER NOT NULL,
  seed_large        INTEGER NOT NULL,
  seed_small        INTEGER NOT NULL,
  created_at        TEXT NOT NULL
);

CREATE TABLE campaign_points (
  campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
  point_hash  TEXT NOT NULL REFERENCES points(point_hash),
  UNIQUE (campaign_id, point_hash)
);
CREATE INDEX campaign_points_by_point ON campaign_points(point_hash);

-- One row per attempt. host/pid/process_start identify the process that owns a 'running'
-- row (the orchestrator that will finish or fail it), see points_to_run in docs/store.md.
CREATE TABLE runs (
  id              INTEGER PRIMARY KEY,
  point_hash      TEXT NOT NULL REFERENCES points(point_hash),
  campaign_id     INTEGER REFERENCES campaigns(id),  -- the campaign being run at the time
  status          TEXT NOT NULL
                  CHECK (status IN ('pending', 'running', 'done', 'failed')),
  error           TEXT CHECK (status <> 'failed' OR error IS NOT NULL),
  lammps_version  TEXT,
  tool_version    TEXT NOT NULL,
  git_revision    TEXT NOT NULL,
  host            TEXT NOT NULL,
  pid             INTEGER NOT NULL,
  process_start   TEXT NOT NULL DEFAULT '',  -- boot id and start time of pid
  started_at      TEXT NOT NULL,
  ended_at        TEXT,
  wall_seconds    REAL,
  steps           INTEGER,
  workdir         TEXT
)sql";
// The rest of version 1, after the columns of `runs` (a new database gets the columns of
// later versions there, kSchemaNewRunsColumns).
constexpr std::string_view kSchemaV1Tail = R"sql(
);
CREATE INDEX runs_by_point ON runs(point_hash, id);
-- A point is done at most once and run by at most one process at a time.
CREATE UNIQUE INDEX one_done_run_per_point ON runs(point_hash) WHERE status = 'done';
CREATE UNIQUE INDEX one_running_run_per_point ON runs(point_hash) WHERE status = 'running';

-- Pressure tensor of `compute pressure NULL pair` (minus the particle stress) at each
-- thermo output of the shear run; step and time count from the start of that run,
-- strain = shear_rate * time. NOT NULL also rejects NaN (sqlite stores NaN as NULL).
CREATE TABLE stress_samples (
  run_id  INTEGER NOT NULL REFERENCES runs(id),
  step    INTEGER NOT NULL,
  time    REAL NOT NULL,
  strain  REAL NOT NULL,
  pxx     REAL NOT NULL,
  pyy     REAL NOT NULL,
  pzz     REAL NOT NULL,
  pxy     REAL NOT NULL,
  pxz     REAL NOT NULL,
  pyz     REAL NOT NULL,
  PRIMARY KEY (run_id, step)
) WITHOUT ROWID;

-- Averages of one done run. Written with the samples by finish_run; the analysis may
-- rewrite a row (record_analysis) and fill the nullable columns.
CREATE TABLE point_results (
  run_id              INTEGER PRIMARY KEY REFERENCES runs(id),
  point_hash          TEXT NOT NULL REFERENCES points(point_hash),
  eta_r               REAL,     -- -<P_xy> / (eta_f shear_rate)
  eta_r_err           REAL,     -- its standard error
  n_samples           INTEGER NOT NULL,  -- samples in the average
  steady_from_strain  REAL,     -- start of the averaging window; NULL: whole series
  quality_flags       TEXT NOT NULL DEFAULT '',  -- comma-separated, '' = none
  analysis_json       TEXT,     -- anything else the analysis reports
  analysed_at         TEXT NOT NULL
);

CREATE VIEW results AS
WITH latest AS (SELECT point_hash, MAX(id) AS run_id FROM runs GROUP BY point_hash)
SELECT p.point_hash, c.name AS campaign, p.phi, p.mu, p.a_over_L, p.stiffness_number,
       p.stokes_number, p.strain, p.size_ratio, p.seed, p.replica,
       COALESCE(r.status, 'pending') AS status, r.error, pr.eta_r, pr.eta_r_err,
       p.n_particles, p.lammps_timestep AS timestep, r.steps, r.wall_seconds,
       p.kt_over_kn, p.h_min, p.h_cut, p.realised_a_over_L, p.shear_rate,
       pr.n_samples, pr.steady_from_strain, pr.quality_flags, r.id AS run_id,
       r.lammps_version, r.tool_version, r.git_revision, r.host, r.started_at, r.ended_at,
       r.workdir
FROM campaign_points cp
JOIN campaigns c ON c.id = cp.campaign_id
JOIN points p ON p.point_hash = cp.point_hash
LEFT JOIN latest l ON l.point_hash = p.point_hash
LEFT JOIN runs r ON r.id = l.run_id
LEFT JOIN point_results pr ON pr.run_id = r.id
ORDER BY c.name, cp.rowid;

-- Every sample with its instantaneous reduced viscosity, for plots against strain.
CREATE VIEW samples AS
SELECT s.run_id, r.point_hash, s.step, s.time, s.strain, s.pxx, s.pyy, s.pzz, s.pxy,
       s.pxz, s.pyz, -s.pxy / (p.fluid_viscosity * p.shear_rate) AS eta_r
FROM stress_samples s
JOIN runs r ON r.id = s.run_id
JOIN points p ON p.point_hash = r.point_hash;
)sql";

// Version 2: fits of the flow curve (`flow-curve` records each one) and, per fit, every
// point it was given or left out, with the reason.
constexpr std::string_view kSchemaV2Fits = R"sql(
CREATE TABLE fits (
  id               INTEGER PRIMARY KEY,
  campaign         TEXT,              -- campaign name; NULL: points of every campaign
  model            TEXT NOT NULL,     -- maron-pierce, free, boyer-phi, boyer-mu
  created_at       TEXT NOT NULL,
  parameters_json  TEXT NOT NULL,     -- {"parameters": {name: {value, std_error, fixed}}, ...}
  chi2             REAL,              -- NULL when the fit did not run
  dof              INTEGER NOT NULL,  -- used points - free parameters
  chi2_per_dof     REAL,              -- NULL when dof = 0
  converged        INTEGER NOT NULL CHECK (converged IN (0, 1)),
  message          TEXT NOT NULL DEFAULT '',
  where_clause     TEXT NOT NULL DEFAULT '',  -- flow-curve --where ('' = none)
  include_flagged  INTEGER NOT NULL CHECK (include_flagged IN (0, 1))
);
CREATE TABLE fit_points (
  fit_id      INTEGER NOT NULL REFERENCES fits(id),
  point_hash  TEXT NOT NULL REFERENCES points(point_hash),
  used        INTEGER NOT NULL CHECK (used IN (0, 1)),  -- in the data the fit was given
  reason      TEXT NOT NULL DEFAULT '',                 -- why it was left out
  PRIMARY KEY (fit_id, point_hash)
) WITHOUT ROWID;
CREATE INDEX fit_points_by_point ON fit_points(point_hash);
)sql";

// Version 3 (docs/scaling.md): the orchestrator's heartbeat of a running row, so that a
// run whose node died shows as stale; and the origin of a row merged from a task database
// ("<point_hash>@<host>:<pid>:<started_at>" of the task's row), so that merging twice
// copies nothing twice.
constexpr std::string_view kSchemaV3Scaling = R"sql(
ALTER TABLE runs ADD COLUMN heartbeat_at TEXT;
ALTER TABLE runs ADD COLUMN origin TEXT;
CREATE UNIQUE INDEX runs_by_origin ON runs(origin) WHERE origin IS NOT NULL;
)sql";

// Version 4 (docs/control.md): fix rheo/control's outputs beside each sample, the shear
// rate and the volume fraction (NULL in runs without the fix: the imposed rate, a fixed
// volume); the strain column then holds the fix's accumulated strain. The samples view
// divides by the sample's own rate where there is one.
constexpr std::string_view kSchemaV4Control = R"sql(
ALTER TABLE stress_samples ADD COLUMN shear_rate REAL;
ALTER TABLE stress_samples ADD COLUMN volume_fraction REAL;
DROP VIEW samples;
CREATE VIEW samples AS
SELECT s.run_id, r.point_hash, s.step, s.time, s.strain, s.pxx, s.pyy, s.pzz, s.pxy,
       s.pxz, s.pyz, -s.pxy / (p.fluid_viscosity * COALESCE(s.shear_rate, p.shear_rate))
       AS eta_r, COALESCE(s.shear_rate, p.shear_rate) AS shear_rate,
       COALESCE(s.volume_fraction, p.phi) AS volume_fraction
FROM stress_samples s
JOIN runs r ON r.id = s.run_id
JOIN points p ON p.point_hash = r.point_hash;
)sql";

// The version new_database_schema() creates. Migrations appended later are applied to a
// new file after it, in the same transaction, like to any older file.
constexpr int kNewDatabaseVersion = 3;

// A new database is created at version kNewDatabaseVersion in one script: the columns
// that versions 2-3 ALTER into `runs` are in its CREATE TABLE (same names, types and order as the
// ALTERs give). Each ALTER TABLE re-parses and re-checks the whole schema; the two of
// version 3 cost more than creating all of version 1 (new task databases and main
// databases are created on the path of every first point). Both paths give the same
// tables, columns, indexes, foreign keys and views (PRAGMA table_info/index_list/
// index_info/foreign_key_list compared when this was written).
constexpr std::string_view kSchemaNewRunsColumns = R"sql(,
  heartbeat_at    TEXT,
  origin          TEXT)sql";
constexpr std::string_view kSchemaNewV3Rest = R"sql(
CREATE UNIQUE INDEX runs_by_origin ON runs(origin) WHERE origin IS NOT NULL;
)sql";

const std::string& schema_v1() {
  static const std::string sql = std::string(kSchemaV1Head) + std::string(kSchemaV1Tail);
  return sql;
}

std::int64_t pragma_int(sqlite::Connection& db, const char* name,
                        const std::string& schema = "main") {
  return db.scalar_int("PRAGMA " + schema + "." + name);
}

}  // namespace

const std::string& new_database_schema() {
  static const std::string sql = std::string(kSchemaV1Head) +
                                 std::string(kSchemaNewRunsColumns) +
                                 std::string(kSchemaV1Tail) + std::string(kSchemaV2Fits) +
                                 std::string(kSchemaNewV3Rest);
  return sql;
}

const std::vector<Migration>& schema_migrations() {
  static const std::vector<Migration> migrations = {
      {1, schema_v1()}, {2, kSchemaV2Fits}, {3, kSchemaV3Scaling}, {4, kSchemaV4Control}};
  return migrations;
}

int latest_schema_version() { return schema_migrations().back().version; }

std::int64_t check_compatible(sqlite::Connection& db, const std::string& schema) {
  // The version and the tables must be read from one commit: another process may create
  // the file between two reads (user_version 0, then its tables: "not a rheo-campaign
  // database"). Inside a caller's transaction its snapshot (or lock) already holds.
  std::optional<sqlite::Transaction> snapshot;
  if (sqlite3_get_autocommit(db.handle())) snapshot.emplace(db, sqlite::Transaction::Kind::read);
  const auto version = pragma_int(db, "user_version", schema);
  if (version > latest_schema_version()) {
    throw IncompatibleDatabase("database schema version " + std::to_string(version) +
                               " is newer than this rheo-campaign (" +
                               std::to_string(latest_schema_version()) + "): update the tool");
  }
  const auto application = pragma_int(db, "application_id", schema);
  if (version > 0 && application != kApplicationId) {
    throw IncompatibleDatabase("not a rheo-campaign database (application_id " +
                               std::to_string(application) + ")");
  }
  if (version == 0 &&
      db.scalar_int("SELECT count(*) FROM " + schema + ".sqlite_schema") > 0) {
    throw IncompatibleDatabase("not a rheo-campaign database (it has tables but no schema "
                               "version)");
  }
  if (snapshot) snapshot->commit();
  return version;
}

void migrate(sqlite::Connection& db) {
  // Up to date (every open after the first): no write transaction at all. Opening a
  // database is on the path of every point (orchestrator, merge), and taking the write
  // lock once per migration cost more than the rest of the open.
  if (check_compatible(db) >= latest_schema_version()) return;
  // The pending migrations in one transaction: a new file is created in one commit.
  sqlite::Transaction transaction(db);
  // Re-check under the write lock: another process may have migrated meanwhile.
  const auto version = check_compatible(db);
  if (version == 0) {  // a new file: versions 1..kNewDatabaseVersion in one script
    db.exec(new_database_schema());
    db.exec("PRAGMA application_id = " + std::to_string(kApplicationId));
    db.exec("PRAGMA user_version = " + std::to_string(kNewDatabaseVersion));
  }
  // Later migrations (a new file too, for those appended after new_database_schema).
  for (const Migration& migration : schema_migrations()) {
    if (pragma_int(db, "user_version") >= migration.version) continue;
    db.exec(migration.sql);
    db.exec("PRAGMA application_id = " + std::to_string(kApplicationId));
    db.exec("PRAGMA user_version = " + std::to_string(migration.version));
  }
  transaction.commit();
}

}  // namespace rheo
