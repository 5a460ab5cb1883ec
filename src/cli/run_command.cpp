// `rheo-campaign run SPEC [--db PATH] [--jobs N] [--ranks-per-point P] [--task i --of T]`
#include <fmt/format.h>
#include <malloc.h>
#include <sys/resource.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "cli/option_checks.h"
#include "cli/stop_report.h"
#include "run/campaign_runner.h"
#include "run/restart_interval.h"
#include "run/worker_process.h"
#include "scale/ensemble_mode.h"
#include "scale/local_task_store.h"
#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/spec_file.h"
#include "store/db_path.h"

namespace rheo::cli {

int run_command(const RunArgs& args) {
  // The orchestrator frees and allocates the same few MB per point (logs, samples,
  // SQLite's page cache); glibc would hand freed memory back to the kernel and fault it
  // in again, a page fault per 4 KB, about 90 a point. Keep it: the orchestrator is small
  // and lives as long as its campaign.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  // Everything is validated before the database is opened: bad input stores nothing.
  // The file is read once: the text stored is the text parsed.
  const std::string spec_text = read_spec_file(args.spec_path);
  const CampaignSpec spec = parse_campaign_spec(spec_text, args.spec_path);
  check_restart_every(args.restart_every_strain);
  check_writable_db_path(args.db_path);
  if (args.task < 0 || args.task >= args.task_count)
    throw InputError("--task", std::to_string(args.task),
                     fmt::format("must be in [0, {}) for --of {}", args.task_count,
                                 args.task_count));
  CampaignRunOptions options;
  options.db_path = args.db_path;
  options.template_dir = template_dir();
  options.worker_executable = lammps_executable_path();
  options.jobs = bounded_jobs(args.jobs, args.ranks_per_point, "--jobs");
  options.ranks_per_point = args.ranks_per_point;
  options.task = args.task;
  options.task_count = args.task_count;
  options.show_progress = !args.quiet;
  options.restart_every_strain = args.restart_every_strain;

  if (const auto role = ensemble_role(args.ranks_per_point)) {
    if (!role->orchestrator) return 0;
    release_core_binding();
    options.jobs = role->points_at_once;
    fmt::print("ensemble mode: {} ranks, {} ranks per point: {} points at once\n", role->world,
               args.ranks_per_point, options.jobs);
  }

  // A task database (docs/scaling.md): done points of the main database are skipped.
  const bool array_task = std::getenv("SLURM_ARRAY_TASK_ID") && args.task_count > 1;
  std::optional<LocalTaskStore> task_store;
  if (args.task_store || array_task) {
    task_store.emplace(args.db_path, args.task);
    options.db_path = task_store->local_path();
    options.publish_path = task_store->published_path();
    options.work_root = work_root_for(args.db_path);
    options.skip_done_in = {args.db_path};
  }
  const auto summary = run_campaign(spec, spec_text, options);
  task_store.reset();

  // CPU time of this process (the orchestrator: set-up, rendering, progress, parsing,
  // analysis, store, publishing) and of its ended workers: the orchestration overhead
  // (bench/scaling/run) without a profiler.
  const auto cpu_seconds = [](int who) {
    rusage usage{};
    getrusage(who, &usage);
    const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
  };
  fmt::print("campaign '{}': {} done now, {} failed, {} interrupted, {} already done; "
             "database {}; CPU orchestrator {:.3f} s, workers {:.2f} s\n",
             spec.name, summary.done, summary.failed, summary.interrupted, summary.already_done,
             args.db_path,
             cpu_seconds(RUSAGE_SELF), cpu_seconds(RUSAGE_CHILDREN));
  if (summary.stop_signal != 0) return report_stop(summary);
  return summary.failed + summary.interrupted > 0 ? 1 : 0;
}

}  // namespace rheo::cli
