#pragma once
// Runs the pending points of a campaign: renders each point's inputs into its own folder,
// starts a worker process per point (up to `jobs` at once), follows their progress from the
// LAMMPS logs, and stores each outcome, done or failed, as the worker ends.
#include <cstddef>
#include <string>
#include <vector>

#include "spec/campaign_spec.h"

namespace rheo {

struct CampaignRunOptions {
  std::string db_path;
  std::string template_dir;
  std::string worker_executable;  // rheo-campaign-lammps; its `worker` subcommand runs a point
  int jobs = 1;                   // points at once
  int ranks_per_point = 1;        // > 1: each worker runs under mpirun -np ranks
  int task = 0;                   // this task takes points k with k % task_count == task
  int task_count = 1;
  bool show_progress = true;
  double progress_interval_seconds = 10;  // progress lines and heartbeats of running rows
  // Folder of the point folders; empty: work_root_for(db_path). Task databases use the
  // main database's, so that any task finds a killed point's restart files.
  std::string work_root;
  // Other databases (the main one of a task database) whose done points are skipped.
  std::vector<std::string> skip_done_in;
  // Non-empty: after every change of db_path (a local file), a snapshot of it is renamed
  // over this path (the task database on the shared file system, docs/scaling.md).
  std::string publish_path;
  // Restart files of the shear run every this much strain (0: none); a retried point with
  // a complete restart file continues from it (docs/scaling.md).
  double restart_every_strain = 2.0;
  // After a stop signal, how long running workers get to end their run at a thermo row
  // and write a restart file before they are killed (below Slurm's default KillWait, 30 s).
  double stop_grace_seconds = 20;
};

struct CampaignRunSummary {
  std::size_t points = 0;         // points of the campaign (all tasks)
  std::size_t already_done = 0;   // skipped: done before this run (or by another task)
  std::size_t done = 0;           // finished by this run
  std::size_t failed = 0;         // failed in this run
  std::size_t interrupted = 0;    // stopped by the stop signal (recorded as failed runs)
  int stop_signal = 0;            // SIGINT, SIGTERM or SIGHUP that stopped this run, or 0
};

// Folder holding one folder per point for a database: "<db without extension>.runs".
std::string work_root_for(const std::string& db_path);

CampaignRunSummary run_campaign(const CampaignSpec& spec, const std::string& spec_json,
                                const CampaignRunOptions& options);

}  // namespace rheo
