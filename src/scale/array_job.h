#pragma once
// The sbatch script of `rheo-campaign array`: one Slurm array task per share of the
// campaign's points, each running `rheo-campaign run SPEC --db MAIN --task-store --task
// $SLURM_ARRAY_TASK_ID --of T`, so that it writes only its own task database
// (docs/scaling.md). Pure: no I/O, every user string shell-quoted.
#include <cstddef>
#include <optional>
#include <string>

namespace rheo {

struct ArrayJobOptions {
  std::string executable;          // absolute path of rheo-campaign
  std::string spec_path;           // absolute path of the spec
  std::string db_path;             // absolute path of the main database
  std::string job_name = "rheo-campaign";
  std::string output_dir;          // where slurm-%A_%a.out go (absolute)
  std::size_t points = 0;          // shares of the campaign: points, or chains of points
                                   // under warm starts (a task runs whole chains)
  std::size_t points_per_task = 1;
  int ranks_per_point = 1;         // --ntasks of each task
  std::string time_limit;          // HH:MM:SS or D-HH:MM:SS; empty: partition default
  std::string partition;           // empty: default partition
  std::optional<int> max_running;  // the %K throttle of --array
};

// Number of array tasks: ceil(points / points_per_task), at least 1.
std::size_t array_task_count(std::size_t points, std::size_t points_per_task);

// "0-(T-1)" or "0-(T-1)%K".
std::string array_range(std::size_t tasks, std::optional<int> max_running);

// Throws std::invalid_argument naming the option for a malformed --time, --partition
// (Slurm names: [A-Za-z0-9_.-]+) or job name, or counts out of range.
void validate_array_options(const ArrayJobOptions& options);

// The whole script, starting with "#!/bin/bash".
// Minutes of a Slurm time limit (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS), as
// validated by render_sbatch_script.
double time_limit_minutes(const std::string& limit);

std::string render_sbatch_script(const ArrayJobOptions& options);

}  // namespace rheo
