#include "cli/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/input_error.h"

namespace fs = std::filesystem;

namespace rheo::cli {

void check_output_file(const char* option, const std::string& path) {
  if (path.empty()) throw InputError(option, path, "must name a file");
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(option, path, "its directory does not exist");
  const auto status = fs::status(p, ec);
  if (fs::is_directory(status)) throw InputError(option, path, "is a directory");
  const bool exists = fs::exists(status);
  if (exists && !fs::is_regular_file(status))
    throw InputError(option, path, "is not a regular file");
  // access() answers for the real user, and for root too on a read-only mount (EROFS).
  const fs::path& target = exists ? p : dir;
  if (access(target.c_str(), W_OK) != 0)
    throw InputError(option, path,
                     std::string(exists ? "cannot be written: " : "its directory cannot be "
                                                                  "written: ") +
                         std::strerror(errno));
}

}  // namespace rheo::cli
