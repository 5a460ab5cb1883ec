// `rheo-campaign array SPEC --scheduler slurm --db MAIN [--points-per-task n]
// [--ranks-per-point P] [--time HH:MM:SS] [--partition NAME] [--max-running K] [--dry-run]`:
// writes an sbatch array script whose tasks run their share of the points into task
// databases (docs/scaling.md), submits it and prints the job id. --dry-run lists new, done
// and failed points and the estimated core-hours instead.
#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/commands.h"
#include "common/printable_text.h"
#include "run/worker_process.h"
#include "scale/array_job.h"
#include "scale/collected_status.h"
#include "scale/shell_quote.h"
#include "scale/task_store.h"
#include "run/point_chains.h"
#include "spec/campaign_spec.h"
#include "common/input_error.h"
#include "spec/spec_file.h"
#include "spec/lammps_mapping.h"
#include "spec/point_hash.h"
#include "store/db_path.h"
#include "store/results_store.h"

namespace fs = std::filesystem;

namespace rheo::cli {
namespace {

// Fallback cost when no done point of the same size was measured: particle-steps per
// core-second of a worker's shear stage with lubricate/bmpoly on this kind of machine
// (~21 000-28 000 steps/s at N = 200, ~3 000-6 000 at N = 2000; docs/scaling.md).
constexpr double kParticleStepsPerCoreSecond = 5e6;

std::string run_and_capture(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run: " + command);
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  const int raw = pclose(pipe);
  status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128;
  return out;
}

}  // namespace

int array_command(const ArrayArgs& args) {
  if (args.scheduler != "slurm")
    throw InputError("--scheduler", args.scheduler, "only slurm is supported");
  const std::string spec_text = read_spec_file(args.spec_path);
  const CampaignSpec spec = parse_campaign_spec(spec_text, args.spec_path);
  check_writable_db_path(args.db_path);
  const std::string main_db = fs::absolute(args.db_path).string();

  std::vector<PointRecord> records;
  for (const auto& point : spec.points())
    records.push_back({point_hash(point), canonical_point_json(point), point,
                       map_to_lammps(point)});

  ArrayJobOptions job;
  job.executable = self_executable_path();
  job.spec_path = fs::absolute(args.spec_path).string();
  job.db_path = main_db;
  job.output_dir = (fs::path(task_store_dir(main_db)) / "logs").string();
  // The share is a chain (run/point_chains.h): a task runs whole chains, one by default,
  // in order; without warm starts every point is a chain of its own.
  const auto chains = chain_numbers(records);
  const std::size_t chain_count = records.empty() ? 0 : 1 + *std::max_element(chains.begin(), chains.end());
  job.points = chain_count;
  job.points_per_task = static_cast<std::size_t>(args.points_per_task);
  job.ranks_per_point = args.ranks_per_point;
  job.time_limit = args.time_limit;
  job.partition = args.partition;
  if (args.max_running > 0) job.max_running = args.max_running;
  try {
    validate_array_options(job);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string option = what.substr(0, what.find(':'));
    throw InputError(option, option == "--time" ? args.time_limit : args.partition, what);
  }
  const std::size_t tasks = array_task_count(job.points, job.points_per_task);

  if (args.dry_run) {
    const auto collected = collect_points(main_db, 10);
    std::map<std::string, const CollectedPoint*> by_hash;
    for (const auto& c : collected)
      if (c.campaign == spec.name || !by_hash.count(c.point_hash)) by_hash[c.point_hash] = &c;
    // Measured wall seconds of done points, by particle count.
    std::map<std::int64_t, std::pair<double, int>> measured;
    for (const auto& c : collected)
      if (c.state == "done" && c.wall_seconds) {
        measured[c.n_particles].first += *c.wall_seconds;
        measured[c.n_particles].second += 1;
      }
    if (chain_count == records.size())
      fmt::print("campaign '{}': {} points in {} array tasks ({} per task, {} rank(s) each)\n",
                 spec.name, records.size(), tasks, job.points_per_task, job.ranks_per_point);
    else
      fmt::print("campaign '{}': {} points in {} chains along {}, in {} array tasks ({} "
                 "chain(s) per task, run in order; {} rank(s) each)\n",
                 spec.name, records.size(), chain_count, spec.chain, tasks,
                 job.points_per_task, job.ranks_per_point);
    fmt::print("{:>5}  {:<16}  {:>6}  {:>6}  {:<8}  {:>10}  {}\n", "task", "point", "phi", "N",
               "state", "core-h", "note");
    double core_hours = 0;
    std::map<std::string, int> states;
    for (std::size_t k = 0; k < records.size(); ++k) {
      const auto& r = records[k];
      const auto found = by_hash.find(r.hash);
      std::string state = found == by_hash.end() ? "new" : found->second->state;
      if (state == "pending") state = "new";
      ++states[state];
      const std::int64_t n = r.settings.n_large + r.settings.n_small;
      std::string note;
      double hours = 0;
      if (state != "done") {
        const auto m = measured.find(n);
        if (m != measured.end()) {
          hours = m->second.first / m->second.second * job.ranks_per_point / 3600;
          note = fmt::format("measured ({} done of N = {})", m->second.second, n);
        } else {
          const auto first_stage = r.settings.continued ? r.settings.approach_steps
                                                        : r.settings.create_steps;
          hours = static_cast<double>(first_stage + r.settings.run_steps) * n /
                  kParticleStepsPerCoreSecond / 3600;
          note = "estimated from 5e6 particle-steps per core-second";
        }
        core_hours += hours;
      }
      if (state == "failed" && found != by_hash.end()) note = found->second->detail;
      if (r.settings.continued) note += " (continues from " + r.point.continues_from + ")";
      fmt::print("{:>5}  {:<16}  {:>6g}  {:>6}  {:<8}  {:>10.3g}  {}\n", chains[k] % tasks, r.hash,
                 r.point.phi, n, state, hours, note);
    }
    fmt::print("new {}, done {}, failed {}, running {}, stale {}; estimated {:.3g} core-hours "
               "for the points not done\n",
               states["new"], states["done"], states["failed"], states["running"],
               states["stale"], core_hours);
    fmt::print("--- sbatch script (not submitted) ---\n{}", render_sbatch_script(job));
    return 0;
  }

  fs::create_directories(job.output_dir);
  const std::string script_path = args.script_path.empty()
                                      ? (fs::path(task_store_dir(main_db)) / "array.sbatch").string()
                                      : args.script_path;
  {
    std::ofstream out(script_path);
    out << render_sbatch_script(job);
    if (!out.flush()) throw std::runtime_error("cannot write " + script_path);
  }
  // Submitted held, then the campaign is added to the main database (status reads it
  // with the task databases, and the tasks skip its done points), then released: a
  // failed sbatch leaves the main database as it was, and no task starts before it.
  int status = 0;
  const std::string out =
      run_and_capture("sbatch --parsable --hold " +
                          shell_quote("--output=" + job.output_dir + "/slurm-%A_%a.out") + " " +
                          shell_quote(script_path) + " 2>&1",
                      status);
  if (status != 0) {
    std::fprintf(stderr, "rheo-campaign: sbatch failed (status %d), nothing stored: %s\n", status,
                 printable_text(out).c_str());
    return 1;
  }
  const std::string job_id = out.substr(0, out.find_first_of(";\n"));
  const bool numeric_id = !job_id.empty() && std::all_of(job_id.begin(), job_id.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
  if (!numeric_id)
    throw std::runtime_error("sbatch printed no job id: " + printable_text(out));
  try {
    ResultsStore store = ResultsStore::open(main_db);
    store.add_points(store.upsert_campaign(spec.name, spec_text), records);
  } catch (...) {
    run_and_capture("scancel " + job_id + " 2>&1", status);
    throw;
  }
  const std::string released = run_and_capture("scontrol release " + job_id + " 2>&1", status);
  if (status != 0) {
    std::fprintf(stderr, "rheo-campaign: array job %s is held: scontrol release failed "
                 "(status %d): %s\n", job_id.c_str(), status, printable_text(released).c_str());
    return 1;
  }
  fmt::print("submitted array job {} ({} tasks) from {}\n", job_id, tasks, script_path);
  fmt::print("{}\n", job_id);
  return 0;
}

}  // namespace rheo::cli
