#include "store/read_only_query.h"

#include <sqlite3.h>

#include <fmt/format.h>

#include <chrono>
#include <cctype>
#include <memory>
#include <set>
#include <utility>
#include <variant>

#include "common/input_error.h"
#include "store/db_path.h"
#include "store/read_only_open.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {

struct StatementDeleter {
  void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
};
using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

// What the authorizer refused, for the message.
struct Refusal {
  std::string reason;
};

// The SQL functions a query may call: SQLite's core, date, math, aggregate, window and
// JSON functions. Not: fts3_tokenizer (reads and registers raw pointers), load_extension,
// and anything unknown.
bool allowed_function(std::string_view name) {
  static const std::set<std::string, std::less<>> names = {
      // core scalar
      "abs", "char", "coalesce", "concat", "concat_ws", "format", "glob", "hex", "ifnull",
      "iif", "instr", "length", "like", "likelihood", "likely", "lower", "ltrim", "max",
      "min", "nullif", "octet_length", "printf", "quote", "random", "randomblob", "replace",
      "round", "rtrim", "sign", "soundex", "sqlite_version", "substr", "substring", "trim",
      "typeof", "unhex", "unicode", "unlikely", "upper", "zeroblob",
      // date and time
      "date", "time", "datetime", "julianday", "strftime", "unixepoch", "timediff",
      // math
      "acos", "acosh", "asin", "asinh", "atan", "atan2", "atanh", "ceil", "ceiling", "cos",
      "cosh", "degrees", "exp", "floor", "ln", "log", "log10", "log2", "mod", "pi", "pow",
      "power", "radians", "sin", "sinh", "sqrt", "tan", "tanh", "trunc",
      // aggregate
      "avg", "count", "group_concat", "string_agg", "sum", "total",
      // window
      "row_number", "rank", "dense_rank", "percent_rank", "cume_dist", "ntile", "lag",
      "lead", "first_value", "last_value", "nth_value",
      // JSON (-> and ->> are functions too)
      "json", "json_array", "json_array_length", "json_extract", "json_insert",
      "json_object", "json_patch", "json_remove", "json_replace", "json_set", "json_type",
      "json_valid", "json_quote", "json_group_array", "json_group_object", "->", "->>"};
  std::string lower(name);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return names.count(lower) > 0;
}

// sqlite3_limit of a user statement: far above what a query of a results database needs,
// far below what exhausts memory or time. kMaxLength bounds every string, blob and row
// (zeroblob(1e9) is refused), above the largest stored value (a spec is at most 16 MiB).
constexpr int kMaxLength = 32 << 20;
constexpr int kMaxSqlLength = 1 << 20;
constexpr std::pair<int, int> kLimits[] = {
    {SQLITE_LIMIT_LENGTH, kMaxLength},
    {SQLITE_LIMIT_SQL_LENGTH, kMaxSqlLength},
    {SQLITE_LIMIT_COLUMN, 500},
    {SQLITE_LIMIT_EXPR_DEPTH, 200},
    {SQLITE_LIMIT_COMPOUND_SELECT, 100},
    {SQLITE_LIMIT_VDBE_OP, 1000000},
    {SQLITE_LIMIT_FUNCTION_ARG, 100},
    {SQLITE_LIMIT_ATTACHED, 0},
    {SQLITE_LIMIT_LIKE_PATTERN_LENGTH, 10000},
    {SQLITE_LIMIT_VARIABLE_NUMBER, 0},
    {SQLITE_LIMIT_TRIGGER_DEPTH, 1},
    {SQLITE_LIMIT_WORKER_THREADS, 0},
};
// The rows of a result are kept in memory (and formatted once more): their text and blob
// bytes, plus 16 per value, may reach this.
constexpr std::size_t kMaxResultBytes = std::size_t{1} << 30;

// The progress handler: after the deadline, sqlite stops the statement (SQLITE_INTERRUPT).
struct Deadline {
  std::chrono::steady_clock::time_point at;
  bool passed = false;
};

int past_deadline(void* data) {
  auto* deadline = static_cast<Deadline*>(data);
  deadline->passed = std::chrono::steady_clock::now() > deadline->at;
  return deadline->passed ? 1 : 0;
}

// The connection options a user statement runs under (docs/store.md, "query is read-only").
void harden(sqlite3* db) {
  const std::pair<int, int> options[] = {
      {SQLITE_DBCONFIG_ENABLE_FTS3_TOKENIZER, 0},
      {SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0},
      {SQLITE_DBCONFIG_DEFENSIVE, 1},
      {SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0},
      {SQLITE_DBCONFIG_ENABLE_TRIGGER, 0},
  };
  for (const auto& [option, value] : options) {
    int now = -1;
    if (sqlite3_db_config(db, option, value, &now) != SQLITE_OK || now != value) {
      throw sqlite::SqliteError(SQLITE_ERROR, "sqlite: cannot set connection option " +
                                                  std::to_string(option) + " for a query");
    }
  }
  for (const auto& [limit, value] : kLimits) sqlite3_limit(db, limit, value);
}

std::string action_name(int action) {
  switch (action) {
    case SQLITE_INSERT: return "INSERT";
    case SQLITE_UPDATE: return "UPDATE";
    case SQLITE_DELETE: return "DELETE";
    case SQLITE_ATTACH: return "ATTACH";
    case SQLITE_DETACH: return "DETACH";
    case SQLITE_TRANSACTION: return "transaction control (BEGIN, COMMIT, ...)";
    case SQLITE_SAVEPOINT: return "SAVEPOINT";
    case SQLITE_ALTER_TABLE: return "ALTER TABLE";
    case SQLITE_ANALYZE: return "ANALYZE";
    case SQLITE_REINDEX: return "REINDEX";
    case SQLITE_DROP_INDEX: case SQLITE_DROP_TABLE: case SQLITE_DROP_TRIGGER:
    case SQLITE_DROP_VIEW: case SQLITE_DROP_TEMP_INDEX: case SQLITE_DROP_TEMP_TABLE:
    case SQLITE_DROP_TEMP_TRIGGER: case SQLITE_DROP_TEMP_VIEW: case SQLITE_DROP_VTABLE:
      return "DROP";
    default: return "CREATE or another schema change";
  }
}

// Pragmas that take an argument only to say what to read, e.g. PRAGMA table_info(runs).
bool reads_with_argument(const char* pragma) {
  static const std::set<std::string> names = {"table_info", "table_xinfo", "index_list",
                                              "index_info", "index_xinfo", "foreign_key_list",
                                              "integrity_check", "quick_check"};
  return pragma && names.count(pragma) > 0;
}

int authorize(void* data, int action, const char* arg1, const char* arg2, const char*,
              const char*) {
  auto* refusal = static_cast<Refusal*>(data);
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_FUNCTION:  // arg2: the function's name
      if (arg2 && allowed_function(arg2)) return SQLITE_OK;
      refusal->reason = std::string("the function ") + (arg2 ? arg2 : "?");
      return SQLITE_DENY;
    case SQLITE_INSERT:
    case SQLITE_UPDATE:
    case SQLITE_DELETE:
      // Table-valued pragmas (pragma_table_info) declare their table through sqlite_master;
      // a user's own write to it is still refused by the sqlite3_stmt_readonly check.
      if (arg1 && std::string_view(arg1).substr(0, 7) == "sqlite_") return SQLITE_OK;
      refusal->reason = action_name(action);
      return SQLITE_DENY;
    case SQLITE_PRAGMA:
      if (arg2 == nullptr || reads_with_argument(arg1)) return SQLITE_OK;
      refusal->reason = std::string("PRAGMA ") + (arg1 ? arg1 : "") + " with a value";
      return SQLITE_DENY;
    default:
      refusal->reason = action_name(action);
      return SQLITE_DENY;
  }
}

bool only_space_or_semicolons(std::string_view text) {
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c)) && c != ';') return false;
  }
  return true;
}

bool transient(int code) {
  const int primary = code & 0xff;
  return primary == SQLITE_BUSY || primary == SQLITE_LOCKED || primary == SQLITE_IOERR ||
         primary == SQLITE_NOMEM || primary == SQLITE_CORRUPT;
}

std::string hex_blob(const void* data, int size) {
  static const char* digits = "0123456789abcdef";
  std::string text = "X'";
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (int i = 0; i < size; ++i) {
    text += digits[bytes[i] >> 4];
    text += digits[bytes[i] & 0xf];
  }
  return text + "'";
}

QueryValue column_value(sqlite3_stmt* stmt, int column) {
  switch (sqlite3_column_type(stmt, column)) {
    case SQLITE_INTEGER: return std::int64_t{sqlite3_column_int64(stmt, column)};
    case SQLITE_FLOAT: return sqlite3_column_double(stmt, column);
    case SQLITE_TEXT:
      return std::string(reinterpret_cast<const char*>(sqlite3_column_text(stmt, column)),
                         sqlite3_column_bytes(stmt, column));
    case SQLITE_BLOB:
      return hex_blob(sqlite3_column_blob(stmt, column), sqlite3_column_bytes(stmt, column));
    default: return std::monostate{};
  }
}

}  // namespace

QueryResult run_read_only_query(const std::string& db_path, std::string_view sql,
                                double time_limit_seconds) {
  const std::string statement(sql);
  const auto refuse = [&](const std::string& why) {
    return InputError("--sql", statement, "query is read-only: " + why + " is not allowed");
  };
  if (only_space_or_semicolons(sql)) throw InputError("--sql", statement, "empty statement");
  check_existing_db_path(db_path);

  if (sql.size() > static_cast<std::size_t>(kMaxSqlLength)) {
    throw InputError("--sql", statement.substr(0, 80) + "...",
                     "longer than " + std::to_string(kMaxSqlLength) + " bytes");
  }

  // Three locks: the file is opened read-only, query_only refuses writes, and the
  // authorizer refuses what those two let through (ATTACH, PRAGMA assignments, functions
  // outside the list). Then limits on sizes and time.
  const auto connection = open_read_only_connection(db_path);
  sqlite::Connection& db = *connection;
  harden(db.handle());
  Refusal refusal;
  sqlite3_set_authorizer(db.handle(), authorize, &refusal);

  sqlite3_stmt* raw = nullptr;
  const char* tail = nullptr;
  int rc = sqlite3_prepare_v2(db.handle(), statement.c_str(),
                              static_cast<int>(statement.size()), &raw, &tail);
  StatementPtr stmt(raw);
  if (rc != SQLITE_OK) {
    if ((rc & 0xff) == SQLITE_AUTH || !refusal.reason.empty()) throw refuse(refusal.reason);
    throw InputError("--sql", statement, sqlite3_errmsg(db.handle()));
  }
  if (!stmt) throw InputError("--sql", statement, "empty statement (only comments)");
  if (tail && !only_space_or_semicolons(tail)) {
    sqlite3_stmt* next = nullptr;
    const int next_rc = sqlite3_prepare_v2(db.handle(), tail, -1, &next, nullptr);
    StatementPtr second(next);
    if (next_rc != SQLITE_OK || second) {
      throw InputError("--sql", statement, "give one statement at a time");
    }
  }
  if (!sqlite3_stmt_readonly(stmt.get())) throw refuse("a statement that writes");

  Deadline deadline{std::chrono::steady_clock::now() +
                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(time_limit_seconds))};
  sqlite3_progress_handler(db.handle(), 1000, past_deadline, &deadline);

  QueryResult result;
  const int columns = sqlite3_column_count(stmt.get());
  for (int c = 0; c < columns; ++c) result.columns.push_back(sqlite3_column_name(stmt.get(), c));
  std::size_t result_bytes = 0;
  while ((rc = sqlite3_step(stmt.get())) == SQLITE_ROW) {
    std::vector<QueryValue> row;
    row.reserve(columns);
    for (int c = 0; c < columns; ++c) {
      row.push_back(column_value(stmt.get(), c));
      const auto* text = std::get_if<std::string>(&row.back());
      result_bytes += 16 + (text ? text->size() : 0);
    }
    result.rows.push_back(std::move(row));
    if (result_bytes > kMaxResultBytes) {
      throw InputError("--sql", statement,
                       "the result is larger than " + std::to_string(kMaxResultBytes >> 20) +
                           " MiB (" + std::to_string(result.rows.size()) +
                           " rows so far): select fewer rows or columns");
    }
  }
  if (rc != SQLITE_DONE) {
    if (deadline.passed) {
      throw InputError("--sql", statement,
                       fmt::format("stopped after {:g} s, the time limit of a query", 
                                   time_limit_seconds));
    }
    const std::string message = sqlite3_errmsg(db.handle());
    if (transient(rc)) throw sqlite::SqliteError(rc, "sqlite: query failed: " + message);
    throw InputError("--sql", statement, message);
  }
  return result;
}

}  // namespace rheo
