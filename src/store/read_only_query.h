#pragma once
// `rheo-campaign query`: one SQL statement on a read-only connection. Anything that could
// write or reconfigure (INSERT, DELETE, CREATE, ATTACH, PRAGMA x = y, BEGIN, ...) is
// refused with InputError("--sql", statement, ...) before it runs.
#include <string>
#include <string_view>

#include "store/query_result.h"

namespace rheo {

// The database must exist (see ResultsStore::open_read_only for the checks on the path).
QueryResult run_read_only_query(const std::string& db_path, std::string_view sql);

}  // namespace rheo
