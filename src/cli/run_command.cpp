// `rheo-campaign run SPEC [--db PATH] [--jobs N] [--ranks-per-point P] [--task i --of T]`
#include <fmt/format.h>
#include <malloc.h>
#include <sched.h>
#include <sys/resource.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "cli/option_checks.h"
#include "cli/stop_report.h"
#include "run/campaign_runner.h"
#include "run/worker_process.h"
#include "spec/campaign_spec.h"
#include "spec/input_error.h"
#include "scale/task_store.h"
#include "store/db_path.h"

namespace rheo::cli {

int run_command(const RunArgs& args) {
  // The orchestrator frees and allocates the same few MB per point (logs, samples,
  // SQLite's page cache); glibc would hand freed memory back to the kernel and fault it
  // in again, a page fault per 4 KB (measured ~35 us each on the benchmark machine, 90 a
  // point). Keep it: the orchestrator is small and lives as long as its campaign.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  // Everything is validated before the database is opened: bad input stores nothing.
  const CampaignSpec spec = load_campaign_spec(args.spec_path);
  check_writable_db_path(args.db_path);
  if (args.task < 0 || args.task >= args.task_count)
    throw InputError("--task", std::to_string(args.task),
                     fmt::format("must be in [0, {}) for --of {}", args.task_count,
                                 args.task_count));
  std::ifstream in(args.spec_path);
  std::ostringstream spec_text;
  spec_text << in.rdbuf();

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

  // Ensemble mode (docs/scaling.md): started as K copies by `mpirun -np K`, rank 0 is the
  // orchestrator with K / P points at once, each a worker under its own `mpirun -np P`;
  // the other ranks leave at once, so their cores go to those workers.
  if (const char* size = std::getenv("OMPI_COMM_WORLD_SIZE")) {
    const int world = std::atoi(size);
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    if (rank && std::atoi(rank) != 0) return 0;
    if (world > 1) {
      // mpirun binds rank 0 to one core and its workers would inherit that binding, all
      // sharing the core: give the orchestrator (and so its workers) every core it may use.
      cpu_set_t all;
      CPU_ZERO(&all);
      for (int c = 0; c < CPU_SETSIZE; ++c) CPU_SET(c, &all);
      sched_setaffinity(0, sizeof(all), &all);
      options.jobs = std::max(1, world / args.ranks_per_point);
      fmt::print("ensemble mode: {} ranks, {} ranks per point: {} points at once\n", world,
                 args.ranks_per_point, options.jobs);
    }
  }

  // A task database (docs/scaling.md): live on the local disk, published after every
  // change to MAIN.tasks/task-<i>.db; done points of MAIN are skipped.
  const bool array_task = std::getenv("SLURM_ARRAY_TASK_ID") && args.task_count > 1;
  std::string local_db;
  if (args.task_store || array_task) {
    namespace fs = std::filesystem;
    const std::string published = task_store_path(args.db_path, args.task);
    fs::create_directories(task_store_dir(args.db_path));
    const char* tmp = std::getenv("TMPDIR");
    local_db = (fs::path(tmp && *tmp ? tmp : "/tmp") /
                fmt::format("rheo-task-{}-{}.db", getpid(), args.task))
                   .string();
    std::error_code ec;
    if (fs::exists(published, ec)) fs::copy_file(published, local_db,
                                                fs::copy_options::overwrite_existing);
    options.db_path = local_db;
    options.publish_path = published;
    options.work_root = work_root_for(args.db_path);
    options.skip_done_in = {args.db_path};
  }
  const auto summary = run_campaign(spec, spec_text.str(), options);
  if (!local_db.empty()) {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm"})
      std::filesystem::remove(local_db + suffix, ec);
  }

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
