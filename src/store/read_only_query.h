#pragma once
// `rheo-campaign query`: one SQL statement on a read-only connection. Anything that could
// write or reconfigure (INSERT, DELETE, CREATE, ATTACH, PRAGMA x = y, BEGIN, ...) or call
// a function outside a list (fts3_tokenizer, ...) is refused with
// InputError("--sql", statement, ...) before it runs; sizes (strings, blobs, the result)
// and the running time are bounded (docs/store.md).
#include <string>
#include <string_view>

#include "store/query_result.h"

namespace rheo {

// Seconds a query may run before it is stopped (an InputError on --sql).
inline constexpr double kQueryTimeLimitSeconds = 60;

// The database must exist (see ResultsStore::open_read_only for the checks on the path).
QueryResult run_read_only_query(const std::string& db_path, std::string_view sql,
                                double time_limit_seconds = kQueryTimeLimitSeconds);

}  // namespace rheo
