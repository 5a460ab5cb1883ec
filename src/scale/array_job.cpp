#include "scale/array_job.h"

#include <fmt/format.h>

#include <regex>
#include <stdexcept>
#include <vector>

#include "scale/shell_quote.h"

namespace rheo {

std::size_t array_task_count(std::size_t points, std::size_t points_per_task) {
  if (points_per_task == 0) throw std::invalid_argument("--points-per-task must be >= 1");
  if (points == 0) return 1;
  return (points + points_per_task - 1) / points_per_task;
}

std::string array_range(std::size_t tasks, std::optional<int> max_running) {
  std::string range = fmt::format("0-{}", tasks == 0 ? 0 : tasks - 1);
  if (max_running) range += fmt::format("%{}", *max_running);
  return range;
}

void validate_array_options(const ArrayJobOptions& o) {
  static const std::regex time(R"((\d+-)?\d{1,3}:\d{2}:\d{2}|\d+-\d+(:\d{2})?|\d+)");
  static const std::regex name(R"([A-Za-z0-9_.+-]+)");
  if (!o.time_limit.empty() && !std::regex_match(o.time_limit, time))
    throw std::invalid_argument("--time: '" + o.time_limit +
                                "' is not a Slurm time (HH:MM:SS, D-HH:MM:SS or minutes)");
  if (!o.partition.empty() && !std::regex_match(o.partition, name))
    throw std::invalid_argument("--partition: '" + o.partition +
                                "' is not a Slurm partition name ([A-Za-z0-9_.+-])");
  if (!std::regex_match(o.job_name, name))
    throw std::invalid_argument("job name: '" + o.job_name + "' must match [A-Za-z0-9_.+-]+");
  if (o.ranks_per_point < 1) throw std::invalid_argument("--ranks-per-point must be >= 1");
  if (o.points_per_task < 1) throw std::invalid_argument("--points-per-task must be >= 1");
  if (o.max_running && *o.max_running < 1)
    throw std::invalid_argument("--max-running must be >= 1");
  for (const auto* path : {&o.executable, &o.spec_path, &o.db_path, &o.output_dir})
    if (path->find('\n') != std::string::npos || path->find('\0') != std::string::npos)
      throw std::invalid_argument("paths with newlines cannot go into an sbatch script");
}

double time_limit_minutes(const std::string& limit) {
  // Slurm's forms: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
  double days = 0;
  std::string rest = limit;
  if (const auto dash = limit.find('-'); dash != std::string::npos) {
    days = std::stod(limit.substr(0, dash));
    rest = limit.substr(dash + 1);
  }
  std::vector<double> parts;
  std::size_t start = 0;
  while (true) {
    const auto colon = rest.find(':', start);
    parts.push_back(std::stod(rest.substr(start, colon - start)));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  double minutes = 0;
  if (days > 0 || limit.find('-') != std::string::npos) {
    const double units[] = {60, 1, 1.0 / 60};  // hours, minutes, seconds
    for (std::size_t k = 0; k < parts.size() && k < 3; ++k) minutes += parts[k] * units[k];
  } else if (parts.size() == 3) {
    minutes = parts[0] * 60 + parts[1] + parts[2] / 60;
  } else {
    minutes = parts[0] + (parts.size() > 1 ? parts[1] / 60 : 0);
  }
  return days * 24 * 60 + minutes;
}

std::string render_sbatch_script(const ArrayJobOptions& o) {
  validate_array_options(o);
  const std::size_t tasks = array_task_count(o.points, o.points_per_task);
  std::string s = "#!/bin/bash\n";
  s += "# Written by rheo-campaign array: one task per share of the campaign's points.\n";
  s += "# Each task writes its own database in <db>.tasks/ (docs/scaling.md);\n";
  s += "# collect them with: rheo-campaign merge --db " + shell_quote(o.db_path) + "\n";
  s += fmt::format("#SBATCH --job-name={}\n", o.job_name);
  s += fmt::format("#SBATCH --array={}\n", array_range(tasks, o.max_running));
  s += fmt::format("#SBATCH --ntasks={}\n", o.ranks_per_point);
  s += "#SBATCH --nodes=1\n";
  // SIGTERM to the task (exec'd below: the orchestrator) two minutes before its time
  // limit: running points end at a thermo row and write a restart file, whatever the
  // site's KillWait, and the resubmitted array continues them (docs/scaling.md). Slurm
  // may send it up to a minute early, so not for limits under 10 minutes.
  if (o.time_limit.empty() || time_limit_minutes(o.time_limit) >= 10)
    s += "#SBATCH --signal=B:TERM@120\n";
  if (!o.time_limit.empty()) s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  // #SBATCH lines are not read by a shell: a path with spaces cannot be quoted there, so
  // it is left out (`rheo-campaign array` also passes --output, quoted, to sbatch).
  if (!o.output_dir.empty() &&
      o.output_dir.find_first_of(" \t'\"\\$`") == std::string::npos)
    s += fmt::format("#SBATCH --output={}/slurm-%A_%a.out\n", o.output_dir);
  s += "set -u\n";
  s += fmt::format("exec {} run {} --db {} --task-store --task \"$SLURM_ARRAY_TASK_ID\" "
                   "--of {} --ranks-per-point {} --quiet\n",
                   shell_quote(o.executable), shell_quote(o.spec_path),
                   shell_quote(o.db_path), tasks, o.ranks_per_point);
  return s;
}

}  // namespace rheo
