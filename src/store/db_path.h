#pragma once
// Checks on the --db path before sqlite touches it, so that a bad path is an InputError
// (exit 2) that names it, and nothing is created.
#include <string>

namespace rheo {

// For writing: the file may be missing, but its directory must exist (it is not created).
void check_writable_db_path(const std::string& path);
// For reading: the file must exist.
void check_existing_db_path(const std::string& path);

}  // namespace rheo
