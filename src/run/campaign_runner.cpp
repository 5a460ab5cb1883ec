#include "run/campaign_runner.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "build_info.h"
#include "render/control_commands.h"
#include "render/input_renderer.h"
#include "render/point_file.h"
#include "render/point_folder.h"
#include "run/file_text.h"
#include "run/log_parser.h"
#include "run/point_chains.h"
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
  if (exit.exited_normally && exit.exit_code == kWorkerControlFailed) {
    const auto record = nlohmann::json::parse(read_file_text(dir / kControlRecordFile), nullptr,
                                              false);
    if (record.is_object() && record.value("reason", "") != "") return record["reason"];
  }
  for (const char* log : {kRunLogFile, kCreateLogFile, kApproachLogFile}) {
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

namespace {

// The points of this task: those of chains c with c % task_count == task, chains numbered
// in the spec's order (every task of an array computes the same split without talking to
// the others; without warm starts chain k is point k), less those done or running here
// (runnable) or done in another database.
std::vector<const PointRecord*> task_share(const std::vector<PointRecord>& records,
                                           const CampaignRunOptions& options,
                                           const std::unordered_set<std::string>& runnable,
                                           const std::unordered_set<std::string>& done_elsewhere,
                                           std::size_t& skipped) {
  std::vector<const PointRecord*> share;
  const auto chains = chain_numbers(records);
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (static_cast<int>(chains[k] % options.task_count) != options.task) continue;
    if (!runnable.count(records[k].hash) || done_elsewhere.count(records[k].hash)) {
      ++skipped;
      continue;
    }
    share.push_back(&records[k]);
  }
  return share;
}

// One `run` of a campaign: its share of the points, the workers running them, and what
// has been stored. run() is the loop; each step of a point's life is one method.
class CampaignRun {
 public:
  CampaignRun(const CampaignSpec& spec, const std::string& spec_json,
              const CampaignRunOptions& options)
      : spec_(spec), options_(options),
        // A task database's live copy is private and published by snapshots: it needs
        // no journal on disk or syncs of its own.
        store_(options.publish_path.empty() ? ResultsStore::open(options.db_path)
                                            : ResultsStore::open_private_copy(options.db_path)),
        work_root_(options.work_root.empty() ? work_root_for(options.db_path)
                                             : options.work_root) {
    for (const auto& point : spec.points())
      records_.push_back({point_hash(point), canonical_point_json(point), point,
                          map_to_lammps(point)});
    summary_.points = records_.size();
    campaign_id_ = store_.upsert_campaign(spec.name, spec_json);
    store_.add_points(campaign_id_, records_);
    if (!options.publish_path.empty()) publisher_.emplace(options.db_path, options.publish_path);
  }

  CampaignRunSummary run() {
    take_share();
    while (startable() || !active_.empty()) {
      if (const int signal = wakeup_.stop_signal()) {
        stop_all(signal);
        break;
      }
      finish_ended();
      start_free_slots();
      beat_if_due();
      publish_changes();
      // Until a worker ends, a stop is asked for, or the next heartbeat is due.
      if (!active_.empty())
        wakeup_.wait(std::chrono::ceil<std::chrono::milliseconds>(next_beat() - Clock::now()));
    }
    publish_changes();  // an interrupted run's rows; a task with nothing to run
    report_waiting();
    return summary_;
  }

 private:
  void take_share() {
    const auto runnable_list = store_.points_to_run(campaign_id_);
    const std::unordered_set<std::string> runnable(runnable_list.begin(), runnable_list.end());
    std::unordered_set<std::string> done_elsewhere;
    for (const auto& other : options_.skip_done_in) {
      const auto hashes = done_point_hashes(other);
      done_elsewhere.insert(hashes.begin(), hashes.end());
    }
    share_ = task_share(records_, options_, runnable, done_elsewhere, summary_.already_done);
    // Done points whose state a continued point may start from: here or elsewhere.
    const auto done_here = done_point_hashes(options_.db_path);
    done_.insert(done_here.begin(), done_here.end());
    done_.insert(done_elsewhere.begin(), done_elsewhere.end());
    for (std::size_t k = 0; k < share_.size(); ++k) share_index_.emplace(share_[k]->hash, k);
    share_state_.assign(share_.size(), ShareState::waiting);
    if (options_.show_progress)
      fmt::print("campaign '{}': {} points, {} already done or running elsewhere, {} to run "
                 "here ({} at once)\n",
                 spec_.name, records_.size(), summary_.already_done, share_.size(),
                 options_.jobs);
    std::fflush(stdout);
  }

  // Ended workers first, so that their slots are filled in the same round.
  void finish_ended() {
    for (std::size_t i = 0; i < active_.size();) {
      if (auto exit = active_[i].process.poll()) {
        finish(active_[i], *exit);
        active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
  }

  // What a waiting point of the share may do now (point_chains.h): a fresh point starts;
  // a continued one starts once the point it continues from is done and left its final
  // state, waits while that one waits or runs here, fails when it failed here or left no
  // state, and is blocked when that one is out of this run's hands (running elsewhere,
  // interrupted, taken by another orchestrator).
  enum class ChainGate { start, wait, previous_failed, state_missing, blocked };
  ChainGate gate(std::size_t k) const {
    const std::string& previous = share_[k]->point.continues_from;
    if (previous.empty()) return ChainGate::start;
    const auto in_share = share_index_.find(previous);
    if (in_share != share_index_.end()) {
      const ShareState before = share_state_[in_share->second];
      if (before == ShareState::waiting || before == ShareState::started) return ChainGate::wait;
      if (before == ShareState::failed) return ChainGate::previous_failed;
    }
    if (!done_.count(previous)) return ChainGate::blocked;
    std::error_code ec;
    return fs::exists(work_root_ / previous / kFinalStateFile, ec) ? ChainGate::start
                                                                   : ChainGate::state_missing;
  }

  // Points of the share in order, each once its chain lets it.
  void start_free_slots() {
    for (std::size_t k = 0; k < share_.size(); ++k) {
      if (static_cast<int>(active_.size()) >= options_.jobs) return;
      if (share_state_[k] != ShareState::waiting) continue;
      const PointRecord& record = *share_[k];
      const std::string& previous = record.point.continues_from;
      switch (gate(k)) {
        case ChainGate::start:
          share_state_[k] = start(record) ? ShareState::started : ShareState::skipped;
          break;
        case ChainGate::previous_failed:
          share_state_[k] = ShareState::failed;
          fail_unstarted(record, fmt::format("not run: the point it continues from, {}, failed "
                                             "in this run (rerun the campaign to retry both)",
                                             previous));
          break;
        case ChainGate::state_missing:
          share_state_[k] = ShareState::failed;
          fail_unstarted(record,
                         fmt::format("not run: the point it continues from, {}, is done but its "
                                     "final state {} is missing from its folder (another work "
                                     "folder?)",
                                     previous, (work_root_ / previous / kFinalStateFile).string()));
          break;
        case ChainGate::wait:     // its turn comes after the one before it
        case ChainGate::blocked:  // report_waiting says so
          break;
      }
    }
  }

  // Whether a point of the share waits for something this run will still decide.
  bool startable() const {
    for (std::size_t k = 0; k < share_.size(); ++k)
      if (share_state_[k] == ShareState::waiting && gate(k) != ChainGate::blocked) return true;
    return false;
  }

  // A continued point never started: its run row says why (the chain it is part of).
  void fail_unstarted(const PointRecord& record, const std::string& reason) {
    RunStart run_start;
    run_start.point_hash = record.hash;
    run_start.campaign_id = campaign_id_;
    run_start.workdir = (work_root_ / record.hash).string();
    run_start.tool_version = kToolVersion;
    run_start.git_revision = kGitRevision;
    const auto run_id = store_.begin_run(run_start);
    if (!run_id) return;
    store_.fail_run(*run_id, reason);
    ++summary_.failed;
    unpublished_ = true;
    if (options_.show_progress)
      fmt::print("{} phi={:g}: FAILED: {}\n", record.hash, record.point.phi, reason);
    std::fflush(stdout);
  }

  // Points left waiting for a point another orchestrator is running (the chain goes on
  // when this campaign is run again after it).
  void report_waiting() const {
    if (!options_.show_progress || summary_.stop_signal) return;
    for (std::size_t k = 0; k < share_.size(); ++k)
      if (share_state_[k] == ShareState::waiting)
        fmt::print("{} phi={:g}: not started: the point it continues from, {}, is running "
                   "elsewhere; run the campaign again when it is done\n",
                   share_[k]->hash, share_[k]->point.phi, share_[k]->point.continues_from);
    std::fflush(stdout);
  }

  // False when the point turned out done or taken by another orchestrator.
  bool start(const PointRecord& record) {
    const fs::path dir = work_root_ / record.hash;
    RunStart run_start;
    run_start.point_hash = record.hash;
    run_start.campaign_id = campaign_id_;
    run_start.workdir = dir.string();
    run_start.tool_version = kToolVersion;
    run_start.git_revision = kGitRevision;
    const auto run_id = store_.begin_run(run_start);
    if (!run_id) {  // done or taken by a live orchestrator since we listed it
      ++summary_.already_done;
      return false;
    }
    // A retried point continues from its newest complete restart file if it has one (the
    // old log kept as run.part<k>.log); otherwise it starts from a clean folder: stale
    // logs must not be read as its own.
    std::error_code ec;
    const auto restart = fs::exists(dir, ec) ? newest_complete_restart(dir) : std::nullopt;
    if (restart) {
      prepare_resume(dir, *restart);
      render_resume_input(options_.template_dir, record.settings, record.point, dir.string(),
                          options_.restart_every_strain, *restart);
      if (options_.show_progress)
        fmt::print("{} phi={:g}: resuming from the restart file of step {}\n", record.hash,
                   record.point.phi, *restart);
    } else {
      fs::remove_all(dir, ec);
      fs::create_directories(dir);
      render_point_inputs(options_.template_dir, record.settings, record.point, dir.string(),
                          options_.restart_every_strain);
      // A continued point starts from a copy of the one before's final state: a rerun of
      // that point must not change what this one started from.
      if (record.settings.continued)
        fs::copy_file(work_root_ / record.point.continues_from / kFinalStateFile,
                      dir / kPreviousStateFile, fs::copy_options::overwrite_existing);
    }
    write_point_file(dir, record.point);
    auto process = WorkerProcess::start(
        worker_command(options_.worker_executable, dir.string(), options_.ranks_per_point),
        (dir / kWorkerOutputFile).string());
    active_.push_back({record, *run_id, ++started_, dir, process, Clock::now(), 0,
                       Clock::now(), LogProgress((dir / kRunLogFile).string())});
    unpublished_ = true;
    if (options_.show_progress)
      fmt::print("[{}/{}] {} phi={:g}: started ({}{} particles, {})\n", started_,
                 share_.size(), record.hash, record.point.phi,
                 record.settings.continued
                     ? fmt::format("continues from {}, ", record.point.continues_from)
                     : std::string(),
                 record.settings.n_large + record.settings.n_small,
                 // Under imposed stress the rate, hence the step count, is an output.
                 record.settings.control == ControlMode::stress
                     ? fmt::format("imposed stress {:.4g}, until strain {:g}",
                                   record.settings.target_stress, record.point.strain)
                     : fmt::format("{} shear steps", record.settings.run_steps));
    std::fflush(stdout);
    return true;
  }

  // Stores what a worker leaves: a result, an interruption or a failure.
  void finish(ActiveWorker& w, const WorkerExit& exit) {
    const double wall = std::chrono::duration<double>(Clock::now() - w.started).count();
    const auto run_log = parse_lammps_log(read_file_text(w.dir / kRunLogFile));
    const bool complete = exit.exited_normally && exit.exit_code == 0 &&
                          !run_log.blocks.empty() && run_log.blocks.back().complete() &&
                          !run_log.error;
    std::string outcome;
    ShareState& state = share_state_[share_index_.at(w.record.hash)];
    state = ShareState::failed;
    if (complete) {
      const std::size_t failed_before = summary_.failed;
      outcome = store_result(w, run_log, wall);
      if (summary_.failed == failed_before) {
        state = ShareState::done;
        done_.insert(w.record.hash);
      }
    } else if (exit.exited_normally && exit.exit_code == kWorkerInterrupted) {
      // Stopped by a signal (ours after a stop, or the scheduler's to the worker itself).
      const auto restart = newest_complete_restart(w.dir);
      const std::string reason =
          restart ? fmt::format("interrupted at step {}; a rerun continues from its restart "
                                "file", *restart)
                  : "interrupted before the shear run; a rerun starts it again";
      store_.fail_run(w.run_id, reason);
      ++summary_.interrupted;
      state = ShareState::interrupted;
      outcome = "INTERRUPTED: " + reason;
    } else {
      const std::string reason = failure_reason(w.dir, exit);
      store_.fail_run(w.run_id, reason);
      ++summary_.failed;
      outcome = "FAILED: " + reason;
    }
    unpublished_ = true;
    if (options_.show_progress)
      fmt::print("[{}/{}] {} phi={:g} ({:.0f} s): {}\n", w.ordinal, share_.size(),
                 w.record.hash, w.record.point.phi, wall, outcome);
    std::fflush(stdout);
  }

  // A complete run's series and analysis into the store; the outcome line.
  std::string store_result(const ActiveWorker& w, const ParsedLog& run_log, double wall) {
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
      store_.finish_run(w.run_id, series, result, completion);
      remove_restart_files(w.dir);  // done: nothing will resume from them
      ++summary_.done;
      std::string outcome =
          result.eta_r ? fmt::format("done, eta_r = {:.4g} +- {:.2g}", *result.eta_r,
                                     result.eta_r_err.value_or(NAN))
                       : "done, eta_r undefined";
      if (!result.quality_flags.empty()) outcome += " [" + result.quality_flags + "]";
      return outcome;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      const std::string reason = what.rfind("numerically unstable", 0) == 0
                                     ? what
                                     : "could not store the run: " + what;
      store_.fail_run(w.run_id, reason);
      ++summary_.failed;
      return "FAILED: " + reason;
    }
  }

  // Workers end their run at the next thermo row and write a restart file; one that does
  // not within the grace is killed and continues from its last periodic one.
  void stop_all(int signal) {
    for (auto& w : active_) w.process.terminate();
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(
                                                 options_.stop_grace_seconds));
    for (auto& w : active_) {
      std::optional<WorkerExit> exit;
      while (!(exit = w.process.poll()) && Clock::now() < deadline)
        wakeup_.wait(std::chrono::milliseconds(50));
      if (exit) {
        finish(w, *exit);
        continue;
      }
      w.process.kill_now();
      w.process.wait();
      store_.fail_run(w.run_id, fmt::format("interrupted by signal {}: killed after {:g} s "
                                            "without stopping",
                                            signal, options_.stop_grace_seconds));
      ++summary_.interrupted;
      share_state_[share_index_.at(w.record.hash)] = ShareState::interrupted;
    }
    active_.clear();
    unpublished_ = true;
    summary_.stop_signal = signal;
  }

  Clock::time_point next_beat() const {
    return last_beat_ + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(options_.progress_interval_seconds));
  }

  // Heartbeats: `status` tells a live run from one whose node died (docs/scaling.md).
  void beat_if_due() {
    if (active_.empty() || Clock::now() <= next_beat()) return;
    last_beat_ = Clock::now();
    for (auto& w : active_) store_.heartbeat(w.run_id);
    unpublished_ = true;
    if (options_.show_progress) print_progress();
  }

  void print_progress() {
    for (auto& w : active_) {
      const auto now = Clock::now();
      const double elapsed = std::chrono::duration<double>(now - w.started).count();
      const auto steps = w.progress.read();
      if (!steps) {
        fmt::print("[{}/{}] {} phi={:g}: creating packing ({:.0f} s)\n", w.ordinal,
                   share_.size(), w.record.hash, w.record.point.phi, elapsed);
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
      // Under control, the measured output: the rate (imposed stress) or phi (pressure).
      const auto measured_rate = w.progress.value(kControlRateColumn);
      const auto measured_phi = w.progress.value(kControlPhiColumn);
      const double strain = w.progress.value(kControlStrainColumn)
                                .value_or(static_cast<double>(*steps) * s.timestep * s.shear_rate);
      std::string measured;
      if (s.control == ControlMode::stress && measured_rate)
        measured = fmt::format(", shear rate {:.4g}", *measured_rate);
      if (s.control == ControlMode::pressure && measured_phi)
        measured = fmt::format(", phi {:.4f}", *measured_phi);
      // An oscillation's strain goes back and forth: its progress is in cycles.
      const std::string done =
          s.protocol == ShearProtocol::oscillatory
              ? fmt::format("cycle {:.2f} of {:g}", static_cast<double>(*steps) * s.timestep *
                                                       s.angular_frequency / (2 * M_PI),
                            w.record.point.cycles)
              : s.protocol == ShearProtocol::reversal  // the path strain, at |rate| constant
              ? fmt::format("strain {:.2f} of {:g}",
                            static_cast<double>(*steps) * s.timestep * s.shear_rate,
                            w.record.point.strain + s.reversal_strain)
              : fmt::format("strain {:.2f} of {:g}", strain, w.record.point.strain);
      fmt::print("[{}/{}] {} phi={:g}: {}{}, {} ({:.0f} s)\n", w.ordinal, share_.size(),
                 w.record.hash, w.record.point.phi, done, measured, rate, elapsed);
      w.last_steps = static_cast<double>(*steps);
      w.last_reading = now;
    }
    std::fflush(stdout);
  }

  // The task database is published once per round of changes (docs/scaling.md): a point
  // that ends and the next that starts make one snapshot, taken before the orchestrator
  // sleeps again, so nothing stored waits for a later event to be published.
  void publish_changes() {
    if (publisher_ && unpublished_) publisher_->publish();
    unpublished_ = false;
  }

  const CampaignSpec& spec_;
  const CampaignRunOptions& options_;
  ResultsStore store_;
  const fs::path work_root_;
  std::vector<PointRecord> records_;
  std::int64_t campaign_id_ = 0;
  std::optional<SnapshotPublisher> publisher_;
  bool unpublished_ = true;  // the campaign and its points, before any point starts
  WorkerWakeup wakeup_;      // SIGCHLD and the stop signals
  std::vector<const PointRecord*> share_;
  // Where each point of the share stands in this run; a continued point waits for the one
  // before it (point_chains.h).
  // skipped: done or taken by another orchestrator after the share was listed.
  enum class ShareState { waiting, started, done, failed, interrupted, skipped };
  std::vector<ShareState> share_state_;
  std::unordered_map<std::string, std::size_t> share_index_;  // hash -> index in share_
  std::unordered_set<std::string> done_;  // done points: stored before or in this run
  std::size_t started_ = 0;
  std::vector<ActiveWorker> active_;
  Clock::time_point last_beat_ = Clock::now();
  CampaignRunSummary summary_;
};

}  // namespace

CampaignRunSummary run_campaign(const CampaignSpec& spec, const std::string& spec_json,
                                const CampaignRunOptions& options) {
  return CampaignRun(spec, spec_json, options).run();
}

}  // namespace rheo
