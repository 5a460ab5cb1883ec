// `rheo-campaign run SPEC [--db PATH] [--jobs N] [--ranks-per-point P] [--task i --of T]`
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "cli/commands.h"
#include "run/campaign_runner.h"
#include "run/worker_process.h"
#include "spec/campaign_spec.h"
#include "spec/input_error.h"
#include "store/db_path.h"

namespace rheo::cli {

int run_command(const RunArgs& args) {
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
  options.worker_executable = self_executable_path();
  options.jobs = args.jobs;
  options.ranks_per_point = args.ranks_per_point;
  options.task = args.task;
  options.task_count = args.task_count;
  options.show_progress = !args.quiet;
  const auto summary = run_campaign(spec, spec_text.str(), options);

  fmt::print("campaign '{}': {} done now, {} failed, {} already done; database {}\n",
             spec.name, summary.done, summary.failed, summary.already_done, args.db_path);
  if (summary.interrupted) return 130;
  return summary.failed > 0 ? 1 : 0;
}

}  // namespace rheo::cli
