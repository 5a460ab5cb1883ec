#pragma once
// The command line: one file per command under src/cli/, dispatched by main_dispatch.cpp.
// Each command returns the process exit status; InputError thrown from one becomes 2.
#include <string>

namespace rheo::cli {

int main(int argc, char** argv);
int worker_main(int argc, char** argv);

struct RunArgs {
  std::string spec_path;
  std::string db_path;
  int jobs = 1;
  int ranks_per_point = 1;
  int task = 0;
  int task_count = 1;
  bool quiet = false;
  // Write MAIN.tasks/task-<task>.db instead of --db (docs/scaling.md); on by itself in a
  // Slurm array task with --of > 1.
  bool task_store = false;
  double restart_every_strain = 2.0;  // restart files of the shear run (0: none)
};
int run_command(const RunArgs& args);

struct RenderArgs {
  std::string spec_path;
  std::string out_dir;
};
int render_command(const RenderArgs& args);

struct QueryArgs {
  std::string db_path;
  std::string sql;
  std::string format;
};
int query_command(const QueryArgs& args);

struct StatusArgs {
  std::string db_path;
  std::string campaign;
  double stale_minutes = 10;  // a running row whose heartbeat is older is stale
};
int status_command(const StatusArgs& args);

struct FlowCurveArgs {
  std::string db_path;
  std::string campaign;
  std::string where;
  std::string fit;
  std::string plot;
  std::string csv;
  bool json = false;
  bool include_flagged = false;
  std::string normal_stress = "mean";  // P of rate points' Boyer fit: "mean" or "yy"
  std::string law = "maron-pierce";    // thickening campaigns: the Wyart-Cates law
};
int flow_curve_command(const FlowCurveArgs& args);

struct SeriesArgs {
  std::string db_path;
  std::string point_hash;
  std::string plot;
  long long cycle = -1;  // oscillatory: the cycle of the Lissajous figure; -1 = last whole
};
int series_command(const SeriesArgs& args);

struct ConvergenceArgs {
  std::string spec_path;
  std::string point;  // index in the spec's point order, or a point hash
  std::string db_path;
  std::string plot;
  double tolerance = 0.03;
  int jobs = 1;
  bool quiet = false;
};
int convergence_command(const ConvergenceArgs& args);

// `array SPEC --scheduler slurm --db MAIN ...` (src/cli/array_command.cpp)
struct ArrayArgs {
  std::string spec_path;
  std::string scheduler;
  std::string db_path;
  int points_per_task = 1;
  int ranks_per_point = 1;
  std::string time_limit;
  std::string partition;
  int max_running = 0;  // 0: no throttle
  bool dry_run = false;
  std::string script_path;  // where the sbatch script goes; default MAIN.tasks/array.sbatch
};
int array_command(const ArrayArgs& args);

// `merge --db MAIN`: every MAIN.tasks/task-*.db into MAIN (src/cli/merge_command.cpp)
struct MergeArgs {
  std::string db_path;
};
int merge_command(const MergeArgs& args);

// Where the templates are: $RHEO_TEMPLATE_DIR, else the source tree's templates/.
std::string template_dir();

}  // namespace rheo::cli
