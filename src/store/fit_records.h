#pragma once
// Fits of a campaign's flow curve as stored in the `fits` and `fit_points` tables (schema
// version 2, docs/store.md): the parameters with their errors, chi2, and which points the
// fit used or left out, and why. Written by ResultsStore::record_fit.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rheo {
namespace sqlite { class Connection; }

struct FitPointRecord {
  std::string point_hash;
  bool used = false;   // in the data the fit was given
  std::string reason;  // why it was left out ('' when used)
};

struct FitRecord {
  std::string campaign;          // campaign name; empty = every campaign (stored NULL)
  std::string model;             // "maron-pierce", "free", "boyer-phi", "boyer-mu"
  std::string parameters_json;   // {"parameters": {name: {value, std_error, fixed}}, ...}
  std::optional<double> chi2;    // empty when the fit did not run
  int dof = 0;
  std::optional<double> chi2_per_dof;  // empty when dof = 0 or no fit
  bool converged = false;
  std::string message;           // the minimiser's or why no fit was possible
  std::string where_clause;      // the --where condition ('' = none)
  bool include_flagged = false;
  std::vector<FitPointRecord> points;
};

// Inserts the fit and its points; the caller holds the transaction. Returns the fit id.
std::int64_t insert_fit_record(sqlite::Connection& db, const FitRecord& fit);

}  // namespace rheo
