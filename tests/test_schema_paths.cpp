// A new database is created from one script (new_database_schema) instead of replaying
// the migrations that older files went through. Both paths must give the same schema:
// tables with the same columns in the same order, the same indexes on the same columns,
// foreign keys and views with the same columns.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

#include "store/schema.h"
#include "store/sqlite_connection.h"

namespace rheo {
namespace {

// Every row of a query as "a|b|c" lines.
std::vector<std::string> rows(sqlite::Connection& db, const std::string& sql) {
  std::vector<std::string> out;
  auto statement = db.prepare(sql);
  while (statement.step()) {
    std::string line;
    for (int c = 0; c < statement.column_count(); ++c)
      line += (c ? "|" : "") + statement.column_text(c);
    out.push_back(line);
  }
  return out;
}

// The schema as lines that do not depend on how it was created (not the SQL text: ALTER
// TABLE rewrites it differently from CREATE TABLE).
std::vector<std::string> schema_description(sqlite::Connection& db) {
  std::vector<std::string> out;
  const auto objects = rows(db,
      "SELECT type, name, tbl_name FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%' "
      "ORDER BY type, name");
  for (const auto& object : objects) {
    out.push_back("object " + object);
    const std::string type = object.substr(0, object.find('|'));
    const std::string rest = object.substr(object.find('|') + 1);
    const std::string name = rest.substr(0, rest.find('|'));
    if (type == "table" || type == "view")
      for (const auto& c : rows(db, "SELECT cid, name, type, \"notnull\", dflt_value, pk "
                                    "FROM pragma_table_info('" + name + "')"))
        out.push_back(name + " column " + c);
    if (type == "table")
      for (const auto& f : rows(db, "SELECT * FROM pragma_foreign_key_list('" + name + "')"))
        out.push_back(name + " foreign key " + f);
    if (type == "index") {
      for (const auto& c : rows(db, "SELECT seqno, cid, name FROM pragma_index_info('" +
                                        name + "')"))
        out.push_back(name + " indexes " + c);
      // Partial indexes: their WHERE is part of what they enforce.
      for (const auto& w : rows(db, "SELECT substr(sql, instr(sql, ' WHERE ')) FROM "
                                    "sqlite_schema WHERE name = '" + name +
                                    "' AND instr(sql, ' WHERE ') > 0"))
        out.push_back(name + " where " + w);
    }
  }
  return out;
}

TEST(SchemaPaths, NewDatabaseScriptMatchesTheMigrations) {
  sqlite::Connection migrated(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite::Connection scripted(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  // The versions the script stands for, replayed as an old file went through them.
  const int script_version = 3;
  for (const Migration& m : schema_migrations())
    if (m.version <= script_version) migrated.exec(m.sql);
  scripted.exec(new_database_schema());

  const auto a = schema_description(migrated);
  const auto b = schema_description(scripted);
  ASSERT_GT(a.size(), 50u);  // tables, their columns, indexes and views were described
  EXPECT_EQ(a, b);
}

TEST(SchemaPaths, MigrateGivesTheLatestVersionToANewFile) {
  sqlite::Connection db(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  migrate(db);
  EXPECT_EQ(db.scalar_int("PRAGMA user_version"), latest_schema_version());
  EXPECT_EQ(db.scalar_int("PRAGMA application_id"), kApplicationId);
  migrate(db);  // a second open changes nothing
  EXPECT_EQ(db.scalar_int("PRAGMA user_version"), latest_schema_version());
}

}  // namespace
}  // namespace rheo
