// `rheo-campaign query --db PATH [--sql "SELECT …"] [--format table|csv|json]`: read-only.
#include <fmt/format.h>

#include "cli/commands.h"
#include "store/db_path.h"
#include "store/read_only_query.h"
#include "store/row_format.h"

namespace rheo::cli {

int query_command(const QueryArgs& args) {
  check_existing_db_path(args.db_path);
  const auto rows = run_read_only_query(args.db_path, args.sql);
  fmt::print("{}", format_rows(rows, args.format));
  return 0;
}

}  // namespace rheo::cli
