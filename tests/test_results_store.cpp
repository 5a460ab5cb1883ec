// The results store on real SQLite files in a temporary directory: schema, idempotent
// points, run life cycle, atomic finish_run (also under kill -9), abandoned runs, the
// read-only query and the row formats.
#include "temp_dir.h"
#include "store/results_store.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/input_error.h"
#include "store/row_format.h"
#include "store/schema.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {
using test_support::TempDir;
namespace fs = std::filesystem;

// The seed's case (phi = 0.5: L = 14.6381, 100 + 100 particles) with phi and replica varied.
PointRecord seed_point(const std::string& hash, double phi, int replica = 0) {
  PointRecord record;
  record.hash = hash;
  record.json = fmt::format(R"({{"phi":{},"replica":{}}})", phi, replica);
  DimensionlessPoint& p = record.point;
  p.a_over_L = 1 / 14.6381;
  p.stiffness_number = 1e-5;
  p.stokes_number = 1e-2;
  p.mu = 0.1;
  p.phi = phi;
  p.strain = 3;
  p.seed = 123456 + 2 * replica;
  p.replica = replica;
  LammpsSettings& s = record.settings;
  s.n_large = 100;
  s.n_small = 100;
  s.box_length = 14.6381;
  s.realised_a_over_L = 1 / 14.6381;
  s.k_t = 7000;
  s.mu = 0.1;
  s.shear_rate = 0.001;
  s.fluid_viscosity = 0.1;
  s.drag_coefficient = 1.88;
  s.drag_scale_large = 1.4;
  s.h_min = 0.001;
  s.h_cut = 0.05;
  s.timestep = 1e-4;
  s.create_steps = 1000000;
  s.run_steps = 30000000;
  s.thermo_every = 10000;
  s.seed_large = p.seed;
  s.seed_small = p.seed + 1;
  return record;
}

StressSeries ramp_series(std::size_t n) {
  StressSeries series;
  for (std::size_t k = 0; k < n; ++k) {
    StressSample sample;
    sample.step = static_cast<std::int64_t>(k) * 10000;
    sample.time = static_cast<double>(k);  // dt = 1e-4
    sample.pressure = {1.0 + k, 2.0, 3.0, -0.001 * static_cast<double>(k), 0.5, -0.5};
    series.samples.push_back(sample);
  }
  return series;
}

RunStart start_for(const std::string& hash, std::int64_t campaign_id) {
  RunStart start;
  start.point_hash = hash;
  start.campaign_id = campaign_id;
  start.workdir = "/runs/" + hash;
  start.tool_version = "0.1.0";
  start.git_revision = "abc1234";
  return start;
}

PointResult averages(double eta_r, double err, std::int64_t n) {
  PointResult result;
  result.eta_r = eta_r;
  result.eta_r_err = err;
  result.n_samples = n;
  return result;
}

RunCompletion completion(std::int64_t steps, double wall) {
  return RunCompletion{steps, wall, "29 Sep 2021 - Update 2"};
}

std::int64_t count(const ResultsStore& store, const std::string& sql) {
  const QueryResult result = store.query(sql);
  return std::get<std::int64_t>(result.rows.at(0).at(0));
}

std::string text(const QueryValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  ADD_FAILURE() << "not text";
  return "";
}

// A pid that existed and is gone (reaped).
std::int64_t dead_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

// Campaign "demo" with three points p045, p050, p055.
struct DemoStore {
  TempDir dir;
  ResultsStore store = ResultsStore::open(dir.file("results.db"));
  std::int64_t campaign = store.upsert_campaign("demo", R"({"name":"demo"})");
  DemoStore() {
    store.add_points(campaign, {seed_point("p045", 0.45), seed_point("p050", 0.50),
                                seed_point("p055", 0.55)});
  }
};

TEST(ResultsStore, CreatesTheSchemaInAnEmptyFile) {
  TempDir dir;
  const std::string path = dir.file("new.db");
  {
    ResultsStore store = ResultsStore::open(path);
    EXPECT_TRUE(fs::exists(path));
    EXPECT_EQ(count(store, "PRAGMA user_version"), latest_schema_version());
    EXPECT_EQ(count(store, "PRAGMA application_id"), kApplicationId);
    sqlite::Connection raw(path, SQLITE_OPEN_READONLY);
    auto mode = raw.prepare("PRAGMA journal_mode");
    ASSERT_TRUE(mode.step());
    EXPECT_EQ(mode.column_text(0), "wal");
    const QueryResult objects = store.query(
        "SELECT name FROM sqlite_schema WHERE type IN ('table', 'view') ORDER BY name");
    std::vector<std::string> names;
    for (const auto& row : objects.rows) names.push_back(text(row[0]));
    EXPECT_EQ(names, (std::vector<std::string>{"campaign_points", "campaigns", "fit_points",
                                               "fits", "point_results", "points", "results",
                                               "runs", "samples", "stress_samples"}));
    const QueryResult results = store.query("SELECT * FROM results");
    const std::vector<std::string> required = {
        "point_hash", "campaign", "phi", "mu", "a_over_L", "stiffness_number",
        "stokes_number", "strain", "size_ratio", "seed", "replica", "status", "error",
        "eta_r", "eta_r_err", "n_particles", "timestep", "steps", "wall_seconds"};
    ASSERT_GE(results.columns.size(), required.size());
    EXPECT_EQ(std::vector<std::string>(results.columns.begin(),
                                       results.columns.begin() + required.size()),
              required);
    EXPECT_TRUE(results.rows.empty());
  }
  // Reopening migrates nothing and keeps what is there.
  ResultsStore store = ResultsStore::open(path);
  EXPECT_EQ(count(store, "PRAGMA user_version"), latest_schema_version());
}

TEST(ResultsStore, MissingDirectoryIsAnInputErrorAndCreatesNothing) {
  TempDir dir;
  const std::string path = dir.file("no/such/dir/results.db");
  try {
    ResultsStore::open(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--db");
    EXPECT_EQ(e.value(), path);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.file("no")));

  try {
    ResultsStore::open_read_only(dir.file("absent.db"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--db");
    EXPECT_NE(std::string(e.what()).find("no such database file"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir.file("absent.db")));
  EXPECT_THROW(ResultsStore::open(dir.path().string()), InputError);  // a directory
}

TEST(ResultsStore, RefusesFilesThatAreNotItsDatabasesAndLeavesThemAlone) {
  TempDir dir;
  const std::string text_file = dir.file("notes.txt");
  std::ofstream(text_file) << "phi,eta_r\n0.5,12\n this is not sqlite, at least 100 bytes long "
                              "so that sqlite reads a header from it ..................\n";
  try {
    ResultsStore::open(text_file);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--db");
  }

  const std::string foreign = dir.file("other.db");
  {
    sqlite::Connection db(foreign, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    db.exec("CREATE TABLE t (x); INSERT INTO t VALUES (1)");
  }
  const auto size = fs::file_size(foreign);
  EXPECT_THROW(ResultsStore::open(foreign), InputError);
  EXPECT_EQ(fs::file_size(foreign), size);
  EXPECT_FALSE(fs::exists(foreign + "-wal"));  // journal mode was not switched
  {
    sqlite::Connection db(foreign, SQLITE_OPEN_READWRITE);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM t"), 1);
  }

  const std::string newer = dir.file("newer.db");
  { ResultsStore::open(newer); }
  {
    sqlite::Connection db(newer, SQLITE_OPEN_READWRITE);
    db.exec("PRAGMA user_version = 99");
  }
  try {
    ResultsStore::open(newer);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST(ResultsStore, UpsertCampaignKeepsItsIdAndUpdatesTheSpec) {
  TempDir dir;
  ResultsStore store = ResultsStore::open(dir.file("results.db"));
  const auto id = store.upsert_campaign("demo", R"({"v":1})");
  EXPECT_EQ(store.upsert_campaign("demo", R"({"v":2})"), id);
  EXPECT_NE(store.upsert_campaign("seed", "{}"), id);
  EXPECT_EQ(store.find_campaign("demo"), std::optional<std::int64_t>(id));
  EXPECT_FALSE(store.find_campaign("nope").has_value());
  EXPECT_EQ(text(store.query("SELECT spec_json FROM campaigns WHERE name = 'demo'").rows[0][0]),
            R"({"v":2})");
}

TEST(ResultsStore, AddPointsIsIdempotentAndSharesPointsBetweenCampaigns) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  store.add_points(demo.campaign, {seed_point("p045", 0.45), seed_point("p050", 0.50),
                                   seed_point("p055", 0.55)});
  EXPECT_EQ(count(store, "SELECT count(*) FROM points"), 3);
  EXPECT_EQ(count(store, "SELECT count(*) FROM campaign_points"), 3);

  const auto other = store.upsert_campaign("wider", "{}");
  store.add_points(other, {seed_point("p050", 0.50), seed_point("p060", 0.60)});
  EXPECT_EQ(count(store, "SELECT count(*) FROM points"), 4);
  EXPECT_EQ(count(store, "SELECT count(*) FROM campaign_points"), 5);
  EXPECT_EQ(count(store, "SELECT count(*) FROM results WHERE campaign = 'wider'"), 2);

  // Derived values are stored next to the dimensionless ones.
  const QueryResult row = store.query(
      "SELECT n_particles, n_large, box_length, k_t, shear_rate, lammps_timestep, run_steps, "
      "timestep, seed_small FROM points WHERE point_hash = 'p050'");
  ASSERT_EQ(row.rows.size(), 1u);
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][0]), 200);
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][1]), 100);
  EXPECT_DOUBLE_EQ(std::get<double>(row.rows[0][2]), 14.6381);
  EXPECT_DOUBLE_EQ(std::get<double>(row.rows[0][3]), 7000);
  EXPECT_DOUBLE_EQ(std::get<double>(row.rows[0][4]), 0.001);
  EXPECT_DOUBLE_EQ(std::get<double>(row.rows[0][5]), 1e-4);
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][6]), 30000000);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(row.rows[0][7]));  // timestep "auto"
  EXPECT_EQ(std::get<std::int64_t>(row.rows[0][8]), 123457);

  // Same hash, different point: refused, and the whole call is rolled back.
  PointRecord clash = seed_point("p045", 0.46);
  EXPECT_THROW(store.add_points(other, {seed_point("p070", 0.70), clash}), std::runtime_error);
  EXPECT_EQ(count(store, "SELECT count(*) FROM points"), 4);
  EXPECT_THROW(store.add_points(12345, {seed_point("p070", 0.70)}), std::runtime_error);
}

TEST(ResultsStore, RunLifeCycleFillsTheResultsView) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  EXPECT_EQ(store.points_to_run(demo.campaign),
            (std::vector<std::string>{"p045", "p050", "p055"}));

  const auto run = store.begin_run(start_for("p050", demo.campaign));
  ASSERT_TRUE(run.has_value());
  // Running under this (live) process: not to run, and nobody else may start it.
  EXPECT_EQ(store.points_to_run(demo.campaign), (std::vector<std::string>{"p045", "p055"}));
  EXPECT_FALSE(store.begin_run(start_for("p050", demo.campaign)).has_value());
  EXPECT_EQ(store.status_counts(demo.campaign).running, 1);

  store.finish_run(*run, ramp_series(301), averages(12.5, 0.25, 201), completion(3000000, 42.5));
  EXPECT_EQ(count(store, "SELECT count(*) FROM stress_samples"), 301);
  const QueryResult last = store.query(
      "SELECT step, time, strain, pxx, pxy, eta_r FROM samples WHERE step = 3000000");
  ASSERT_EQ(last.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(std::get<double>(last.rows[0][1]), 300.0);
  EXPECT_DOUBLE_EQ(std::get<double>(last.rows[0][2]), 0.3);  // shear_rate * time
  EXPECT_DOUBLE_EQ(std::get<double>(last.rows[0][3]), 301.0);
  EXPECT_DOUBLE_EQ(std::get<double>(last.rows[0][4]), -0.3);
  EXPECT_DOUBLE_EQ(std::get<double>(last.rows[0][5]), 3000.0);  // -pxy / (0.1 * 0.001)

  const QueryResult view = store.query(
      "SELECT status, error, eta_r, eta_r_err, n_particles, timestep, steps, wall_seconds, "
      "campaign, lammps_version, n_samples FROM results WHERE point_hash = 'p050'");
  ASSERT_EQ(view.rows.size(), 1u);
  const auto& r = view.rows[0];
  EXPECT_EQ(text(r[0]), "done");
  EXPECT_TRUE(std::holds_alternative<std::monostate>(r[1]));
  EXPECT_DOUBLE_EQ(std::get<double>(r[2]), 12.5);
  EXPECT_DOUBLE_EQ(std::get<double>(r[3]), 0.25);
  EXPECT_EQ(std::get<std::int64_t>(r[4]), 200);
  EXPECT_DOUBLE_EQ(std::get<double>(r[5]), 1e-4);
  EXPECT_EQ(std::get<std::int64_t>(r[6]), 3000000);
  EXPECT_DOUBLE_EQ(std::get<double>(r[7]), 42.5);
  EXPECT_EQ(text(r[8]), "demo");
  EXPECT_EQ(text(r[9]), "29 Sep 2021 - Update 2");
  EXPECT_EQ(std::get<std::int64_t>(r[10]), 201);

  // Done once: not to run again, cannot be begun or finished again.
  EXPECT_EQ(store.points_to_run(demo.campaign), (std::vector<std::string>{"p045", "p055"}));
  EXPECT_FALSE(store.begin_run(start_for("p050", demo.campaign)).has_value());
  EXPECT_THROW(store.finish_run(*run, ramp_series(1), {}, {}), std::runtime_error);
  EXPECT_THROW(store.fail_run(*run, "late"), std::runtime_error);

  const StressSeries back = store.stress_series(*run);
  ASSERT_EQ(back.samples.size(), 301u);
  EXPECT_EQ(back.samples[7].step, 70000);
  EXPECT_EQ(back.samples[7].pressure, ramp_series(8).samples[7].pressure);

  PointResult reanalysed = averages(11.0, 0.5, 150);
  reanalysed.steady_from_strain = 0.15;
  reanalysed.quality_flags = "short_window";
  store.record_analysis(*run, reanalysed);
  const QueryResult again = store.query(
      "SELECT eta_r, n_samples, steady_from_strain, quality_flags FROM results "
      "WHERE point_hash = 'p050'");
  EXPECT_DOUBLE_EQ(std::get<double>(again.rows[0][0]), 11.0);
  EXPECT_EQ(std::get<std::int64_t>(again.rows[0][1]), 150);
  EXPECT_DOUBLE_EQ(std::get<double>(again.rows[0][2]), 0.15);
  EXPECT_EQ(text(again.rows[0][3]), "short_window");
}

TEST(ResultsStore, FailedRunsAreRetriedAndKeepTheirError) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  const auto run = store.begin_run(start_for("p055", demo.campaign));
  ASSERT_TRUE(run.has_value());
  const std::string error =
      "ERROR: Lost atoms: original 200 current 199 (src/thermo.cpp:439)\n"
      "Last command: run 30000000";
  store.fail_run(*run, error);
  EXPECT_EQ(text(store.query("SELECT error FROM results WHERE point_hash = 'p055'").rows[0][0]),
            error);
  EXPECT_EQ(store.status_counts(demo.campaign).failed, 1);
  EXPECT_EQ(store.points_to_run(demo.campaign),
            (std::vector<std::string>{"p045", "p050", "p055"}));

  const auto retry = store.begin_run(start_for("p055", demo.campaign));
  ASSERT_TRUE(retry.has_value());
  EXPECT_GT(*retry, *run);
  EXPECT_EQ(text(store.query("SELECT status FROM results WHERE point_hash = 'p055'").rows[0][0]),
            "running");
  EXPECT_EQ(count(store, "SELECT count(*) FROM runs WHERE point_hash = 'p055'"), 2);
}

TEST(ResultsStore, FinishRunStoresNothingWhenASampleIsRejected) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  const auto run = store.begin_run(start_for("p045", demo.campaign));
  ASSERT_TRUE(run.has_value());
  StressSeries series = ramp_series(1000);
  series.samples[500].pressure[3] = std::nan("");  // a blown-up run; NOT NULL rejects it
  try {
    store.finish_run(*run, series, averages(10, 1, 1000), completion(10000000, 5));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sample 500 (step 5000000)"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(count(store, "SELECT count(*) FROM stress_samples"), 0);
  EXPECT_EQ(count(store, "SELECT count(*) FROM point_results"), 0);
  EXPECT_EQ(text(store.query("SELECT status FROM runs").rows[0][0]), "running");

  // A repeated step is rejected the same way.
  StressSeries repeated = ramp_series(10);
  repeated.samples[9].step = repeated.samples[8].step;
  EXPECT_THROW(store.finish_run(*run, repeated, averages(10, 1, 10), completion(90000, 1)),
               std::runtime_error);
  EXPECT_EQ(count(store, "SELECT count(*) FROM stress_samples"), 0);

  // The run is still open and can be finished (or failed) properly.
  store.finish_run(*run, ramp_series(1000), averages(10, 1, 1000), completion(9990000, 5));
  EXPECT_EQ(count(store, "SELECT count(*) FROM stress_samples"), 1000);
  EXPECT_EQ(store.status_counts(demo.campaign).done, 1);
}

// The guarantee behind "kill -9 of run, then run again": a process killed in the middle of
// finish_run leaves the run 'running' without a single sample.
TEST(ResultsStore, KillNineDuringFinishRunLeavesNoPartialRows) {
  TempDir dir;
  const std::string path = dir.file("results.db");
  std::optional<std::int64_t> run;
  {
    // Closed before fork(): a child must not inherit a live sqlite connection.
    ResultsStore store = ResultsStore::open(path);
    const auto campaign = store.upsert_campaign("demo", "{}");
    store.add_points(campaign, {seed_point("p050", 0.50)});
    run = store.begin_run(start_for("p050", campaign));
  }
  ASSERT_TRUE(run.has_value());
  const StressSeries series = ramp_series(500000);
  const std::string wal = path + "-wal";

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ResultsStore store = ResultsStore::open(path);
      store.finish_run(*run, series, averages(12, 1, 500000), completion(1, 1));
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  // Kill once the transaction has spilled 4 MB of uncommitted pages into the WAL.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    const auto size = fs::file_size(wal, ec);
    if (!ec && size > 4 * 1024 * 1024) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before the kill: status " << status;
  ASSERT_GT(fs::file_size(wal), 4u * 1024 * 1024);  // killed inside the transaction

  ResultsStore store = ResultsStore::open(path);
  EXPECT_EQ(count(store, "SELECT count(*) FROM stress_samples"), 0);
  EXPECT_EQ(count(store, "SELECT count(*) FROM point_results"), 0);
  EXPECT_EQ(text(store.query("SELECT status FROM runs").rows[0][0]), "running");
  // Its owner (this process) lives on and finishes it: exactly one done run, all rows.
  store.finish_run(*run, series, averages(12, 1, 500000), completion(1, 1));
  EXPECT_EQ(count(store, "SELECT count(*) FROM stress_samples"), 500000);
  EXPECT_EQ(count(store, "SELECT count(*) FROM runs WHERE status = 'done'"), 1);
}

TEST(ResultsStore, RunningRowsOfAGoneOwnerAreAbandonedAndRerun) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  const RunOwner me = RunOwner::current_process();

  RunStart killed = start_for("p045", demo.campaign);  // an orchestrator killed with -9
  killed.owner = RunOwner{me.host, dead_pid(), ""};
  RunStart reused = start_for("p050", demo.campaign);  // our pid, but another process
  reused.owner = RunOwner{me.host, me.pid, "00000000-boot/1"};
  RunStart remote = start_for("p055", demo.campaign);  // cannot be checked from here
  remote.owner = RunOwner{"node-17.cluster", 4242, ""};
  const auto killed_run = store.begin_run(killed);
  ASSERT_TRUE(killed_run.has_value());
  ASSERT_TRUE(store.begin_run(reused).has_value());
  ASSERT_TRUE(store.begin_run(remote).has_value());

  EXPECT_EQ(store.points_to_run(demo.campaign), (std::vector<std::string>{"p045", "p050"}));
  const StatusCounts counts = store.status_counts(demo.campaign);
  EXPECT_EQ(counts.abandoned, 2);
  EXPECT_EQ(counts.running, 1);
  EXPECT_EQ(counts.total(), 3);

  // Rerunning fails the abandoned row in the same transaction that starts the new one.
  const auto rerun = store.begin_run(start_for("p045", demo.campaign));
  ASSERT_TRUE(rerun.has_value());
  const QueryResult old = store.query(
      fmt::format("SELECT status, error FROM runs WHERE id = {}", *killed_run));
  EXPECT_EQ(text(old.rows[0][0]), "failed");
  EXPECT_EQ(text(old.rows[0][1]).rfind("abandoned: its orchestrator (pid " +
                                           std::to_string(killed.owner.pid) + " on " + me.host,
                                       0),
            0u)
      << text(old.rows[0][1]);
  EXPECT_EQ(count(store, "SELECT count(*) FROM runs WHERE status = 'running'"), 3);
  EXPECT_FALSE(store.begin_run(start_for("p055", demo.campaign)).has_value());
}

TEST(RunOwner, LivenessOfProcesses) {
  const RunOwner me = RunOwner::current_process();
  EXPECT_EQ(me.pid, getpid());
  EXPECT_FALSE(me.process_start.empty());
  EXPECT_EQ(owner_alive(me), std::optional<bool>(true));
  EXPECT_EQ(owner_alive(RunOwner{me.host, dead_pid(), ""}), std::optional<bool>(false));
  EXPECT_EQ(owner_alive(RunOwner{me.host, std::numeric_limits<std::int64_t>::max(), ""}),
            std::optional<bool>(false));
  EXPECT_FALSE(owner_alive(RunOwner{"elsewhere", 1, ""}).has_value());

  const pid_t zombie = fork();  // exits at once, not reaped until the end of the test
  if (zombie == 0) _exit(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(owner_alive(RunOwner{me.host, zombie, ""}), std::optional<bool>(false));
  waitpid(zombie, nullptr, 0);
}

TEST(ResultsStore, ConcurrentOrchestratorsCannotBothStartAPoint) {
  DemoStore demo;
  ResultsStore second = ResultsStore::open(demo.store.path());
  const auto first_run = demo.store.begin_run(start_for("p045", demo.campaign));
  ASSERT_TRUE(first_run.has_value());
  EXPECT_FALSE(second.begin_run(start_for("p045", demo.campaign)).has_value());
  EXPECT_EQ(second.points_to_run(demo.campaign), (std::vector<std::string>{"p050", "p055"}));
}

TEST(ResultsStore, StatusTable) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  const auto run = store.begin_run(start_for("p045", demo.campaign));
  store.finish_run(*run, ramp_series(3), averages(9, 1, 3), completion(20000, 1));
  store.fail_run(*store.begin_run(start_for("p050", demo.campaign)), "worker exited with 1");
  store.add_points(store.upsert_campaign("empty", "{}"), {});
  const QueryResult table = store.status_table();
  EXPECT_EQ(format_rows(table, RowFormat::csv),
            "campaign,points,pending,running,abandoned,done,failed\n"
            "demo,3,1,0,0,1,1\n"
            "empty,0,0,0,0,0,0\n");
}

TEST(ResultsStore, ReadOnlyStoreReadsButDoesNotWrite) {
  DemoStore demo;
  demo.store.begin_run(start_for("p045", demo.campaign));
  ResultsStore reader = ResultsStore::open_read_only(demo.store.path());
  EXPECT_EQ(reader.find_campaign("demo"), std::optional<std::int64_t>(demo.campaign));
  EXPECT_EQ(reader.status_counts(demo.campaign).running, 1);
  EXPECT_EQ(reader.points_to_run(demo.campaign), (std::vector<std::string>{"p050", "p055"}));
  EXPECT_EQ(count(reader, "SELECT count(*) FROM results"), 3);
  EXPECT_THROW(reader.upsert_campaign("x", "{}"), std::logic_error);
  EXPECT_THROW(reader.add_points(demo.campaign, {}), std::logic_error);
  EXPECT_THROW(reader.begin_run(start_for("p050", demo.campaign)), std::logic_error);
  EXPECT_THROW(reader.fail_run(1, "x"), std::logic_error);

  TempDir dir;
  { sqlite::Connection(dir.file("empty.db"), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE); }
  EXPECT_THROW(ResultsStore::open_read_only(dir.file("empty.db")), InputError);
}

TEST(ReadOnlyQuery, RefusesEveryStatementThatWrites) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  const std::vector<std::string> writes = {
      "INSERT INTO campaigns (name, spec_json, created_at, updated_at) VALUES ('x','','','')",
      "DELETE FROM points",
      "UPDATE points SET phi = 0",
      "DROP TABLE runs",
      "CREATE TABLE t (x)",
      "CREATE TEMP TABLE t (x)",
      "ALTER TABLE runs ADD COLUMN x",
      "ATTACH DATABASE '" + demo.dir.file("other.db") + "' AS other",
      "ATTACH ':memory:' AS scratch",
      "PRAGMA user_version = 7",
      "PRAGMA journal_mode = DELETE",
      "PRAGMA query_only = 0",
      "PRAGMA journal_mode",  // sqlite counts it as a write (it may switch the journal)
      "BEGIN",
      "VACUUM",
      "VACUUM INTO '" + demo.dir.file("copy.db") + "'",
      "REINDEX",
      "ANALYZE",
      "WITH x AS (SELECT 1) DELETE FROM runs",
  };
  for (const std::string& sql : writes) {
    try {
      store.query(sql);
      ADD_FAILURE() << "accepted: " << sql;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--sql");
      EXPECT_EQ(e.value(), sql);
      EXPECT_NE(std::string(e.what()).find("query is read-only"), std::string::npos)
          << sql << ": " << e.what();
    }
  }
  try {
    store.query("SELECT 1; DELETE FROM points");
    ADD_FAILURE() << "accepted two statements";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one statement"), std::string::npos) << e.what();
  }
  EXPECT_THROW(store.query("UPDATE sqlite_master SET sql = ''"), InputError);
  EXPECT_THROW(store.query("SELEKT * FROM results"), InputError);
  EXPECT_THROW(store.query("  ; "), InputError);
  EXPECT_THROW(store.query("SELECT * FROM no_such_table"), InputError);

  EXPECT_EQ(count(store, "SELECT count(*) FROM points"), 3);
  EXPECT_EQ(count(store, "PRAGMA user_version"), latest_schema_version());
  EXPECT_FALSE(fs::exists(demo.dir.file("other.db")));
  EXPECT_FALSE(fs::exists(demo.dir.file("copy.db")));

  // What reading needs still works.
  EXPECT_EQ(store.query("PRAGMA table_info(runs)").rows.size(), 18u);  // v3 added heartbeat_at, origin
  EXPECT_EQ(count(store, "SELECT count(*) FROM pragma_table_info('points')"), 36);
  EXPECT_EQ(count(store, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n "
                         "WHERE i < 10) SELECT sum(i) FROM n;"),
            55);
  EXPECT_FALSE(store.query("EXPLAIN QUERY PLAN SELECT * FROM results").rows.empty());
}

// A minimal RFC 4180 reader, to check that format_rows' CSV reads back.
std::vector<std::vector<std::string>> parse_csv(const std::string& csv) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  bool row_has_content = false;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    const char c = csv[i];
    if (quoted) {
      if (c == '"' && i + 1 < csv.size() && csv[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      row_has_content = true;
    } else if (c == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
      row_has_content = false;
    } else {
      field += c;
      row_has_content = true;
    }
  }
  if (row_has_content || !field.empty()) rows.back().push_back(field);
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(RowFormat, CsvRoundTrip) {
  QueryResult result;
  result.columns = {"name", "count", "value", "note"};
  result.rows = {
      {std::string("plain"), std::int64_t{1}, 0.1, std::monostate{}},
      {std::string("with, comma"), std::int64_t{-7}, 1.0 / 3.0, std::string("say \"hi\"")},
      {std::string("two\nlines"), std::int64_t{0}, -2.5e-300, std::string(" padded ")},
      {std::string("crlf\r\nend"), std::int64_t{9007199254740993}, 14.6381,
       std::string("\"")},
  };
  const std::string csv = format_rows(result, RowFormat::csv);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "name,count,value,note");
  const auto rows = parse_csv(csv);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], result.columns);
  for (std::size_t r = 0; r < result.rows.size(); ++r) {
    ASSERT_EQ(rows[r + 1].size(), 4u) << r;
    EXPECT_EQ(rows[r + 1][0], std::get<std::string>(result.rows[r][0]));
    EXPECT_EQ(std::stoll(rows[r + 1][1]), std::get<std::int64_t>(result.rows[r][1]));
    EXPECT_EQ(std::stod(rows[r + 1][2]), std::get<double>(result.rows[r][2]));  // exact
    const auto* note = std::get_if<std::string>(&result.rows[r][3]);
    EXPECT_EQ(rows[r + 1][3], note ? *note : "");  // NULL is an empty field
  }
}

TEST(RowFormat, CsvRoundTripOfTheResultsView) {
  DemoStore demo;
  ResultsStore& store = demo.store;
  const auto run = store.begin_run(start_for("p050", demo.campaign));
  store.finish_run(*run, ramp_series(5), averages(12.345678901234567, 0.1, 5),
                   completion(40000, 2.5));
  store.fail_run(*store.begin_run(start_for("p055", demo.campaign)),
                 "ERROR: Lost atoms: original 200 current 199 (src/thermo.cpp:439)\n"
                 "Last command: run 30000000");
  const QueryResult result =
      store.query("SELECT point_hash, phi, status, error, eta_r FROM results");
  const auto rows = parse_csv(format_rows(result, "csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1], (std::vector<std::string>{"p045", "0.45", "pending", "", ""}));
  EXPECT_EQ(rows[2][0], "p050");
  EXPECT_EQ(std::stod(rows[2][4]), 12.345678901234567);
  EXPECT_EQ(rows[3][3], "ERROR: Lost atoms: original 200 current 199 (src/thermo.cpp:439)\n"
                        "Last command: run 30000000");
}

TEST(RowFormat, TableIsAligned) {
  QueryResult result;
  result.columns = {"phi", "status", "eta_r"};
  result.rows = {{0.45, std::string("done"), 8.25},
                 {0.5, std::string("failed"), std::monostate{}},
                 {0.55, std::string("pending\nx"), 123.5}};
  EXPECT_EQ(format_rows(result, RowFormat::table),
            " phi  status      eta_r\n"
            "----  ----------  -----\n"
            "0.45  done         8.25\n"
            " 0.5  failed       NULL\n"
            "0.55  pending\\nx  123.5\n");
}

TEST(RowFormat, JsonKeepsTypesAndOrder) {
  QueryResult result;
  result.columns = {"point_hash", "n", "eta_r", "error"};
  result.rows = {{std::string("p050"), std::int64_t{200}, 12.5, std::monostate{}},
                 {std::string("p055"), std::int64_t{200},
                  std::numeric_limits<double>::infinity(), std::string("ERROR: x")}};
  const auto json = nlohmann::ordered_json::parse(format_rows(result, RowFormat::json));
  ASSERT_TRUE(json.is_array());
  ASSERT_EQ(json.size(), 2u);
  EXPECT_EQ(json[0].dump(), R"({"point_hash":"p050","n":200,"eta_r":12.5,"error":null})");
  EXPECT_TRUE(json[1]["eta_r"].is_null());
  EXPECT_EQ(json[1]["error"], "ERROR: x");
}

TEST(RowFormat, UnknownFormatIsAnInputError) {
  try {
    parse_row_format("xml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--format");
    EXPECT_EQ(e.value(), "xml");
  }
}

}  // namespace
}  // namespace rheo
