#include "run/campaign_runner.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unordered_set>

#include "build_info.h"
#include "render/input_renderer.h"
#include "render/point_file.h"
#include "render/point_folder.h"
#include "run/file_text.h"
#include "run/log_parser.h"
#include "run/progress_reader.h"
#include "run/restart_resume.h"
#include "run/run_summary.h"
#include "run/worker_exit_status.h"
#include "run/worker_process.h"
#include "run/worker_wakeup.h"
#include "scale/snapshot_publisher.h"
#include "scale/task_store.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "store/results_store.h"

namespace fs = std::filesystem;

namespace rheo {

namespace {

using Clock = std::chrono::steady_clock;

struct ActiveWorker {
  PointRecord record;
  std::int64_t run_id = 0;
  std::size_t ordinal = 0;  // 1-based position among the points this run started
  fs::path dir;
  WorkerProcess process;
  Clock::time_point started;
  // Last progress reading, for the step rate between two readings.
  double last_steps = 0;
  Clock::time_point last_reading;
  LogProgress progress;  // of dir/run.log
};

// Why a worker failed, in the words of LAMMPS when it left any.
std::string failure_reason(const fs::path& dir, const WorkerExit& exit) {
  for (const char* log : {kRunLogFile, kCreateLogFile}) {
    const auto parsed = parse_lammps_log(read_file_text(dir / log));
    if (parsed.error) {
      std::string text = fmt::format("{} ({})", parsed.error->text, log);
      if (!parsed.error->last_command.empty())
        text += fmt::format("; last command: {}", parsed.error->last_command);
      return text;
    }
  }
  std::string tail = read_file_text(dir / kWorkerOutputFile);
  if (tail.size() > 2000) tail = tail.substr(tail.size() - 2000);
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
  if (!exit.exited_normally || exit.exit_code != 0) {
    return tail.empty() ? fmt::format("worker {}", exit.describe())
                        : fmt::format("worker {}: {}", exit.describe(), tail);
  }
  return "worker exited cleanly but the shear run's log is incomplete";
}

std::string version_from_line(const std::string& line) {
  // "LAMMPS (29 Sep 2021 - Update 2)" -> "29 Sep 2021 - Update 2"
  const auto open = line.find('(');
  const auto close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close <= open) return line;
  return line.substr(open + 1, close - open - 1);
}

}  // namespace

std::string work_root_for(const std::string& db_path) {
  fs::path path(db_path);
  return (path.parent_path() / (path.stem().string() + ".runs")).string();
}

CampaignRunSummary run_campaign(const CampaignSpec& spec, const std::string& spec_json,
                                const CampaignRunOptions& options) {
  CampaignRunSummary summary;
  // A task database's live copy is private and published by snapshots (below): it needs
  // no journal on disk or syncs of its own.
  ResultsStore store = options.publish_path.empty()
                           ? ResultsStore::open(options.db_path)
                           : ResultsStore::open_private_copy(options.db_path);

  std::vector<PointRecord> records;
  for (const auto& point : spec.points())
    records.push_back({point_hash(point), canonical_point_json(point), point,
                       map_to_lammps(point)});
  summary.points = records.size();
  const std::int64_t campaign_id = store.upsert_campaign(spec.name, spec_json);
  store.add_points(campaign_id, records);

  // This task's share of the campaign: a fixed partition of the spec's point order, so
  // every task of an array computes the same split without talking to the others.
  std::vector<const PointRecord*> share;
  const auto to_run_list = store.points_to_run(campaign_id);
  const std::unordered_set<std::string> to_run(to_run_list.begin(), to_run_list.end());
  std::unordered_set<std::string> done_elsewhere;
  for (const auto& other : options.skip_done_in) {
    const auto hashes = done_point_hashes(other);
    done_elsewhere.insert(hashes.begin(), hashes.end());
  }
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (static_cast<int>(k % options.task_count) != options.task) continue;
    if (!to_run.count(records[k].hash) || done_elsewhere.count(records[k].hash)) {
      ++summary.already_done;
      continue;
    }
    share.push_back(&records[k]);
  }
  if (options.show_progress)
    fmt::print("campaign '{}': {} points, {} already done or running elsewhere, {} to run "
               "here ({} at once)\n",
               spec.name, records.size(), summary.already_done, share.size(), options.jobs);
  std::fflush(stdout);

  const fs::path work_root =
      options.work_root.empty() ? work_root_for(options.db_path) : options.work_root;
  // The task database is published once per round of changes (docs/scaling.md): a point
  // that ends and the next that starts make one snapshot, taken before the orchestrator
  // sleeps again, so nothing stored waits for a later event to be published.
  std::optional<SnapshotPublisher> publisher;
  if (!options.publish_path.empty()) publisher.emplace(options.db_path, options.publish_path);
  bool unpublished = true;  // the campaign and its points, before any point starts
  auto publish_changes = [&] {
    if (publisher && unpublished) publisher->publish();
    unpublished = false;
  };
  WorkerWakeup wakeup;  // SIGCHLD, SIGINT, SIGTERM

  std::vector<ActiveWorker> active;
  std::size_t next = 0;
  std::size_t started = 0;
  auto last_progress = Clock::now();

  auto finish = [&](ActiveWorker& w, const WorkerExit& exit) {
    const double wall =
        std::chrono::duration<double>(Clock::now() - w.started).count();
    const auto run_log = parse_lammps_log(read_file_text(w.dir / kRunLogFile));
    const bool complete = exit.exited_normally && exit.exit_code == 0 &&
                          !run_log.blocks.empty() && run_log.blocks.back().complete() &&
                          !run_log.error;
    std::string outcome;
    if (complete) {
      try {
        // A point resumed from a restart file ran in parts (run.part<k>.log, run.log).
        const auto series = joined_stress_series(w.dir, w.record.settings.timestep, run_log);
        // A run that went unstable (allow_unstable) is failed, never stored as a result.
        if (auto unstable = instability_reason(series, w.record.settings))
          throw std::runtime_error(*unstable);
        auto result = summarise_run(series, w.record.point, w.record.settings,
                                    contact_statistics(run_log, w.record.settings));
        attach_worker_records(result, w.dir.string());
        RunCompletion completion;
        // All chunks of a run continued to a target error (docs/numerics.md).
        completion.steps = series.samples.empty() ? run_log.blocks.back().loop->steps
                                                  : series.samples.back().step;
        completion.wall_seconds = wall;
        completion.lammps_version = version_from_line(run_log.version_line);
        store.finish_run(w.run_id, series, result, completion);
        remove_restart_files(w.dir);  // done: nothing will resume from them
        ++summary.done;
        outcome = result.eta_r ? fmt::format("done, eta_r = {:.4g} +- {:.2g}", *result.eta_r,
                                             result.eta_r_err.value_or(NAN))
                               : "done, eta_r undefined";
        if (!result.quality_flags.empty()) outcome += " [" + result.quality_flags + "]";
      } catch (const std::exception& e) {
        const std::string what = e.what();
        const std::string reason = what.rfind("numerically unstable", 0) == 0
                                       ? what
                                       : "could not store the run: " + what;
        store.fail_run(w.run_id, reason);
        ++summary.failed;
        outcome = "FAILED: " + reason;
      }
    } else if (exit.exited_normally && exit.exit_code == kWorkerInterrupted) {
      // Stopped by a signal (ours after a stop, or the scheduler's to the worker itself).
      const auto restart = newest_complete_restart(w.dir);
      const std::string reason =
          restart ? fmt::format("interrupted at step {}; a rerun continues from its restart "
                                "file", *restart)
                  : "interrupted before the shear run; a rerun starts it again";
      store.fail_run(w.run_id, reason);
      ++summary.interrupted;
      outcome = "INTERRUPTED: " + reason;
    } else {
      const std::string reason = failure_reason(w.dir, exit);
      store.fail_run(w.run_id, reason);
      ++summary.failed;
      outcome = "FAILED: " + reason;
    }
    unpublished = true;
    if (options.show_progress)
      fmt::print("[{}/{}] {} phi={:g} ({:.0f} s): {}\n", w.ordinal, share.size(),
                 w.record.hash, w.record.point.phi, wall, outcome);
    std::fflush(stdout);
  };

  while ((next < share.size() || !active.empty())) {
    if (const int stop = wakeup.stop_signal()) {
      // Workers end their run at the next thermo row and write a restart file; one that
      // does not within the grace is killed and continues from its last periodic one.
      for (auto& w : active) w.process.terminate();
      const auto deadline =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(options.stop_grace_seconds));
      for (auto& w : active) {
        std::optional<WorkerExit> exit;
        while (!(exit = w.process.poll()) && Clock::now() < deadline)
          wakeup.wait(std::chrono::milliseconds(50));
        if (exit) {
          finish(w, *exit);
          continue;
        }
        w.process.kill_now();
        w.process.wait();
        store.fail_run(w.run_id, fmt::format("interrupted by signal {}: killed after {:g} s "
                                             "without stopping",
                                             stop, options.stop_grace_seconds));
        ++summary.interrupted;
      }
      active.clear();
      unpublished = true;
      summary.stop_signal = stop;
      break;
    }

    // Ended workers first, so that their slots are filled in the same round.
    for (std::size_t i = 0; i < active.size();) {
      if (auto exit = active[i].process.poll()) {
        finish(active[i], *exit);
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }

    while (next < share.size() && static_cast<int>(active.size()) < options.jobs) {
      const PointRecord& record = *share[next++];
      const fs::path dir = work_root / record.hash;
      RunStart start;
      start.point_hash = record.hash;
      start.campaign_id = campaign_id;
      start.workdir = dir.string();
      start.tool_version = kToolVersion;
      start.git_revision = kGitRevision;
      const auto run_id = store.begin_run(start);
      if (!run_id) {  // done or taken by a live orchestrator since we listed it
        ++summary.already_done;
        continue;
      }
      // A retried point continues from its newest complete restart file if it has one
      // (the old log kept as run.part<k>.log); otherwise it starts from a clean folder:
      // stale logs must not be read as its own.
      std::error_code ec;
      const auto restart = fs::exists(dir, ec) ? newest_complete_restart(dir) : std::nullopt;
      if (restart) {
        prepare_resume(dir, *restart);
        render_resume_input(options.template_dir, record.settings, record.point, dir.string(),
                            options.restart_every_strain, *restart);
        if (options.show_progress)
          fmt::print("{} phi={:g}: resuming from the restart file of step {}\n", record.hash,
                     record.point.phi, *restart);
      } else {
        fs::remove_all(dir, ec);
        fs::create_directories(dir);
        render_point_inputs(options.template_dir, record.settings, record.point, dir.string(),
                            options.restart_every_strain);
      }
      write_point_file(dir, record.point);
      auto process = WorkerProcess::start(
          worker_command(options.worker_executable, dir.string(), options.ranks_per_point),
          (dir / kWorkerOutputFile).string());
      active.push_back({record, *run_id, ++started, dir, process, Clock::now(), 0, Clock::now(),
                        LogProgress((dir / kRunLogFile).string())});
      unpublished = true;
      if (options.show_progress)
        fmt::print("[{}/{}] {} phi={:g}: started ({} particles, {} shear steps)\n", started,
                   share.size(), record.hash, record.point.phi,
                   record.settings.n_large + record.settings.n_small,
                   record.settings.run_steps);
      std::fflush(stdout);
    }

    bool beat = false;
    if (!active.empty() && Clock::now() - last_progress >
                               std::chrono::duration<double>(options.progress_interval_seconds)) {
      last_progress = Clock::now();
      beat = true;
      // Heartbeats: `status` tells a live run from one whose node died (docs/scaling.md).
      for (auto& w : active) store.heartbeat(w.run_id);
      unpublished = true;
    }
    if (options.show_progress && beat) {
      for (auto& w : active) {
        const auto now = Clock::now();
        const double elapsed = std::chrono::duration<double>(now - w.started).count();
        const auto steps = w.progress.read();
        if (!steps) {
          fmt::print("[{}/{}] {} phi={:g}: creating packing ({:.0f} s)\n", w.ordinal,
                     share.size(), w.record.hash, w.record.point.phi, elapsed);
          continue;
        }
        // The first reading after creation has no earlier one to take a rate from.
        std::string rate = "rate pending";
        if (w.last_steps > 0) {
          const double since = std::chrono::duration<double>(now - w.last_reading).count();
          rate = fmt::format("{:.0f} steps/s",
                             (static_cast<double>(*steps) - w.last_steps) / since);
        }
        const auto& s = w.record.settings;
        fmt::print("[{}/{}] {} phi={:g}: strain {:.2f} of {:g}, {} ({:.0f} s)\n", w.ordinal,
                   share.size(), w.record.hash, w.record.point.phi,
                   static_cast<double>(*steps) * s.timestep * s.shear_rate,
                   w.record.point.strain, rate, elapsed);
        w.last_steps = static_cast<double>(*steps);
        w.last_reading = now;
      }
      std::fflush(stdout);
    }
    publish_changes();
    // Until a worker ends, a stop is asked for, or the next heartbeat is due.
    if (!active.empty()) {
      const auto due = last_progress + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(
                                               options.progress_interval_seconds));
      wakeup.wait(std::chrono::ceil<std::chrono::milliseconds>(due - Clock::now()));
    }
  }
  publish_changes();  // an interrupted run's failed rows; a task with nothing to run
  return summary;
}

}  // namespace rheo
