#pragma once
// Thin RAII layer over the sqlite3 C API: a connection, prepared statements and a
// transaction guard. Errors become SqliteError carrying sqlite's message and the SQL.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace rheo::sqlite {

class SqliteError : public std::runtime_error {
 public:
  SqliteError(int code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }  // primary or extended result code

 private:
  int code_;
};

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);  // exactly one statement
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in sqlite. NaN binds as NULL (sqlite's own rule).
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, std::int64_t{value}); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, std::nullopt_t);
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind(index, std::nullopt);
  }
  // Binds parameters 1, 2, ... in order.
  template <typename... Values>
  Statement& bind_all(const Values&... values) {
    int index = 0;
    (bind(++index, values), ...);  // a comma fold runs left to right
    return *this;
  }

  bool step();  // true: a row is available; false: done
  void run();   // step to completion, ignoring rows
  void reset(); // ready to step again; keeps the bindings

  int column_count() const;
  std::string column_name(int column) const;
  int column_type(int column) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, ...
  bool is_null(int column) const;
  std::int64_t column_int(int column) const;
  double column_double(int column) const;
  std::string column_text(int column) const;
  std::optional<std::int64_t> column_optional_int(int column) const;
  std::optional<double> column_optional_double(int column) const;

  bool read_only() const;  // sqlite3_stmt_readonly
  std::string sql() const;
  sqlite3_stmt* handle() const { return stmt_; }

 private:
  [[noreturn]] void fail(int code, const std::string& what) const;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

class Connection {
 public:
  // flags: SQLITE_OPEN_* ; throws SqliteError naming the path.
  Connection(const std::string& path, int flags);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  void exec(std::string_view sql);  // one or more statements, no results
  Statement prepare(std::string_view sql) { return Statement(db_, sql); }
  std::int64_t last_insert_rowid() const;
  std::int64_t scalar_int(std::string_view sql);  // first column of the first row
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// BEGIN IMMEDIATE (takes the write lock up front, so busy waits happen here and not in the
// middle) ... commit(); destroyed without commit() rolls back. `read`: BEGIN DEFERRED, for
// several reads of one snapshot (they would otherwise each see the latest commit).
class Transaction {
 public:
  enum class Kind { write, read };
  explicit Transaction(Connection& connection, Kind kind = Kind::write);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

// PRAGMA journal_mode = MODE, retried while the file is busy for up to timeout_ms. Leaving
// or entering WAL mode upgrades a read lock to an exclusive one, and sqlite answers
// SQLITE_BUSY at once there instead of calling the busy handler (two processes opening a
// new file at once). Returns the mode sqlite reports.
std::string set_journal_mode(Connection& connection, std::string_view mode, int timeout_ms);

}  // namespace rheo::sqlite
