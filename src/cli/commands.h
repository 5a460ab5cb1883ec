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
};
int flow_curve_command(const FlowCurveArgs& args);

struct SeriesArgs {
  std::string db_path;
  std::string point_hash;
  std::string plot;
};
int series_command(const SeriesArgs& args);

// Where the templates are: $RHEO_TEMPLATE_DIR, else the source tree's templates/.
std::string template_dir();

}  // namespace rheo::cli
