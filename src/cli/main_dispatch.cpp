// The command line. Each command lives in its own file; this one declares the options and
// maps errors to exit statuses: 0 success, 1 some points failed, 2 invalid input.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "build_info.h"
#include "cli/commands.h"
#include "cli/option_checks.h"
#include "run/worker_process.h"
#include "common/input_error.h"

namespace rheo::cli {

int main(int argc, char** argv) {
  // `lmp` and `worker` run LAMMPS: they are rheo-campaign-lammps's (src/lammps_main.cpp),
  // which takes the same arguments verbatim; exec keeps the pid for mpirun and signals.
  if (argc >= 2 && (std::strcmp(argv[1], "lmp") == 0 || std::strcmp(argv[1], "worker") == 0)) {
    const std::string lammps = lammps_executable_path();
    execv(lammps.c_str(), argv);
    std::fprintf(stderr, "rheo-campaign: cannot start %s: %s\n", lammps.c_str(),
                 std::strerror(errno));
    return 127;
  }

  CLI::App app{"rheo-campaign: a virtual rheometer for dense suspensions, on LAMMPS"};
  app.set_version_flag("--version", fmt::format("rheo-campaign {} ({})", kToolVersion,
                                                kGitRevision));
  app.require_subcommand(1);

  RunArgs run;
  auto* run_cmd = app.add_subcommand("run", "run every pending point of a campaign spec");
  run_cmd->add_option("spec", run.spec_path, "campaign spec (JSON)")->required();
  run_cmd->add_option("--db", run.db_path, "SQLite results database")
      ->default_val("rheo-campaign.db");
  run_cmd->add_option("--jobs", run.jobs, "points run at once, one worker process each")
      ->default_val(1)->check(positive_number());
  run_cmd->add_option("--ranks-per-point", run.ranks_per_point,
                      "MPI ranks of each point (domain decomposition via mpirun)")
      ->default_val(1)->check(positive_number());
  run_cmd->add_option("--task", run.task, "this task's index (array jobs)")->default_val(0);
  run_cmd->add_option("--of", run.task_count, "number of tasks sharing the campaign")
      ->default_val(1)->check(positive_number());
  run_cmd->add_flag("--quiet", run.quiet, "no progress lines");
  run_cmd->add_flag("--task-store", run.task_store,
                    "write DB.tasks/task-<task>.db, not --db (array tasks; docs/scaling.md)");
  run_cmd->add_option("--restart-every", run.restart_every_strain,
                      "strain between restart files of a shear run (0: none); a killed "
                      "point continues from its newest one")
      ->default_val(2.0)->check(non_negative_number());

  RenderArgs render;
  auto* render_cmd = app.add_subcommand("render", "write the LAMMPS inputs of every point");
  render_cmd->add_option("spec", render.spec_path, "campaign spec (JSON)")->required();
  render_cmd->add_option("--out", render.out_dir, "output folder, one sub-folder per point")
      ->required();

  QueryArgs query;
  auto* query_cmd = app.add_subcommand("query", "read-only SQL on the results database");
  query_cmd->add_option("--db", query.db_path, "SQLite results database")->required();
  query_cmd->add_option("--sql", query.sql, "a SELECT statement")
      ->default_val("SELECT * FROM results");
  query_cmd->add_option("--format", query.format, "table, csv or json")
      ->default_val("table")->check(CLI::IsMember({"table", "csv", "json"}));

  StatusArgs status;
  auto* status_cmd = app.add_subcommand("status", "points per status, failures and flags");
  status_cmd->add_option("--db", status.db_path, "SQLite results database")->required();
  status_cmd->add_option("--campaign", status.campaign, "only this campaign");
  status_cmd->add_option("--stale-minutes", status.stale_minutes,
                         "a running point whose heartbeat is older is stale")
      ->default_val(10)->check(positive_number());

  ArrayArgs array;
  auto* array_cmd = app.add_subcommand("array", "write and submit a Slurm array job");
  array_cmd->add_option("spec", array.spec_path, "campaign spec (JSON)")->required();
  array_cmd->add_option("--scheduler", array.scheduler, "batch system")
      ->required()->check(CLI::IsMember({"slurm"}));
  array_cmd->add_option("--db", array.db_path, "main SQLite results database")
      ->default_val("rheo-campaign.db");
  array_cmd->add_option("--points-per-task", array.points_per_task,
                        "points per array task (run one after the other)")
      ->default_val(1)->check(positive_number());
  array_cmd->add_option("--ranks-per-point", array.ranks_per_point,
                        "MPI ranks of each point (--ntasks of each array task)")
      ->default_val(1)->check(positive_number());
  array_cmd->add_option("--time", array.time_limit, "time limit per task (HH:MM:SS)");
  array_cmd->add_option("--partition", array.partition, "Slurm partition");
  array_cmd->add_option("--max-running", array.max_running,
                        "tasks running at once (the %K of --array)")
      ->check(positive_number());
  array_cmd->add_option("--script", array.script_path,
                        "where the sbatch script goes (default DB.tasks/array.sbatch)");
  array_cmd->add_flag("--dry-run", array.dry_run,
                      "list new, done and failed points and the core-hours; submit nothing");

  MergeArgs merge;
  auto* merge_cmd = app.add_subcommand("merge", "collect task databases into the main one");
  merge_cmd->add_option("--db", merge.db_path, "main SQLite results database")->required();

  FlowCurveArgs flow;
  auto* flow_cmd = app.add_subcommand("flow-curve", "eta_r(phi) with errors, fits and plots");
  flow_cmd->add_option("--db", flow.db_path, "SQLite results database")->required();
  flow_cmd->add_option("--campaign", flow.campaign, "only this campaign");
  flow_cmd->add_option("--where", flow.where, "extra SQL condition on the results view");
  flow_cmd->add_option("--fit", flow.fit, "maron-pierce, free or boyer")
      ->default_val("maron-pierce")->check(CLI::IsMember({"maron-pierce", "free", "boyer"}));
  flow_cmd->add_option("--plot", flow.plot, "figure file (.png or .svg)");
  flow_cmd->add_option("--csv", flow.csv, "write the table as CSV");
  flow_cmd->add_flag("--json", flow.json, "print JSON instead of a table");
  flow_cmd->add_flag("--include-flagged", flow.include_flagged,
                     "fit flagged points too (error_uncertain points are fitted anyway, "
                     "with inflated errors)");
  flow_cmd->add_option("--normal-stress", flow.normal_stress,
                       "P of the Boyer fit of fixed-volume points: mean (P = tr/3) or yy "
                       "(P_yy, as pressure-imposed points always are)")
      ->default_val("mean")->check(CLI::IsMember({"mean", "yy"}));
  flow_cmd->add_option("--law", flow.law,
                       "shear thickening campaigns: the Wyart-Cates law, maron-pierce (A "
                       "fitted) or unit-amplitude (A = 1)")
      ->default_val("maron-pierce")->check(CLI::IsMember({"maron-pierce", "unit-amplitude"}));

  SeriesArgs series;
  auto* series_cmd = app.add_subcommand("series", "eta_r against strain for one point");
  series_cmd->add_option("--db", series.db_path, "SQLite results database")->required();
  series_cmd->add_option("--point", series.point_hash, "point hash")->required();
  series_cmd->add_option("--plot", series.plot, "figure file (.png or .svg)");
  series_cmd->add_option("--cycle", series.cycle,
                         "oscillatory points: the cycle index of the Lissajous figure "
                         "(default: the last whole cycle)")
      ->check(CLI::NonNegativeNumber);

  ConvergenceArgs conv;
  auto* conv_cmd = app.add_subcommand(
      "convergence", "error against cost over a ladder of numerical settings for one point");
  conv_cmd->add_option("spec", conv.spec_path, "campaign spec (JSON)")->required();
  conv_cmd->add_option("--point", conv.point, "point index (spec order) or hash")->required();
  conv_cmd->add_option("--db", conv.db_path, "SQLite results database")
      ->default_val("convergence.db");
  conv_cmd->add_option("--plot", conv.plot, "figure file (.png or .svg)");
  conv_cmd->add_option("--tolerance", conv.tolerance, "relative error accepted")
      ->default_val(0.03);
  conv_cmd->add_option("--jobs", conv.jobs, "points run at once")
      ->default_val(1)->check(positive_number());
  conv_cmd->add_flag("--quiet", conv.quiet, "no progress lines");

  // CLI11 would take an unknown command for a stray argument ("A subcommand is required").
  if (argc >= 2 && argv[1][0] != '-' && !is_command(app, argv[1])) {
    std::fprintf(stderr, "rheo-campaign: %s\n", unknown_command_message(app, argv[1]).c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*run_cmd) return run_command(run);
    if (*render_cmd) return render_command(render);
    if (*query_cmd) return query_command(query);
    if (*status_cmd) return status_command(status);
    if (*array_cmd) return array_command(array);
    if (*merge_cmd) return merge_command(merge);
    if (*flow_cmd) return flow_curve_command(flow);
    if (*series_cmd) return series_command(series);
    if (*conv_cmd) return convergence_command(conv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "rheo-campaign: invalid input: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rheo-campaign: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace rheo::cli
