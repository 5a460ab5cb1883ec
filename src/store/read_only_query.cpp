#include "store/read_only_query.h"

#include <sqlite3.h>

#include <cctype>
#include <memory>
#include <set>

#include "spec/input_error.h"
#include "store/db_path.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {

constexpr int kBusyTimeoutMs = 30000;

struct StatementDeleter {
  void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
};
using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

// What the authorizer refused, for the message.
struct Refusal {
  std::string reason;
};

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
    case SQLITE_FUNCTION:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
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

QueryResult run_read_only_query(const std::string& db_path, std::string_view sql) {
  const std::string statement(sql);
  const auto refuse = [&](const std::string& why) {
    return InputError("--sql", statement, "query is read-only: " + why + " is not allowed");
  };
  if (only_space_or_semicolons(sql)) throw InputError("--sql", statement, "empty statement");
  check_existing_db_path(db_path);

  // Three locks: the file is opened read-only, query_only refuses writes, and the
  // authorizer refuses what those two let through (ATTACH, PRAGMA assignments).
  sqlite::Connection db(db_path, SQLITE_OPEN_READONLY);
  sqlite3_busy_timeout(db.handle(), kBusyTimeoutMs);
  db.exec("PRAGMA query_only = 1");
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

  QueryResult result;
  const int columns = sqlite3_column_count(stmt.get());
  for (int c = 0; c < columns; ++c) result.columns.push_back(sqlite3_column_name(stmt.get(), c));
  while ((rc = sqlite3_step(stmt.get())) == SQLITE_ROW) {
    std::vector<QueryValue> row;
    row.reserve(columns);
    for (int c = 0; c < columns; ++c) row.push_back(column_value(stmt.get(), c));
    result.rows.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) {
    const std::string message = sqlite3_errmsg(db.handle());
    if (transient(rc)) throw sqlite::SqliteError(rc, "sqlite: query failed: " + message);
    throw InputError("--sql", statement, message);
  }
  return result;
}

}  // namespace rheo
