#pragma once
// The results database schema (docs/store.md) as numbered migrations; PRAGMA user_version
// holds the number of the last one applied.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rheo {
namespace sqlite { class Connection; }

struct Migration {
  int version;           // user_version after this migration
  std::string_view sql;  // statements, run in one transaction
};

// PRAGMA application_id of rheo-campaign databases ("rhec").
inline constexpr std::int32_t kApplicationId = 0x72686563;

const std::vector<Migration>& schema_migrations();
int latest_schema_version();
// Versions 1-3 as one script, for a new file (what those migrations give, without their
// ALTER TABLEs).
const std::string& new_database_schema();

// A database this build cannot use: written by a newer version, or not by rheo-campaign.
class IncompatibleDatabase : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads only: throws IncompatibleDatabase unless the file is empty or a rheo-campaign
// database of a schema version this build knows. `schema`: "main", or the name of an
// attached database. Returns its schema version (PRAGMA user_version).
std::int64_t check_compatible(sqlite::Connection& db, const std::string& schema = "main");

// check_compatible, then the migrations the database lacks, in one transaction; a new
// (empty) file gets versions 1-3 in one script (new_database_schema), then any later ones.
void migrate(sqlite::Connection& db);

}  // namespace rheo
