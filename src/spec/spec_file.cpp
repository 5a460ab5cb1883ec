#include "spec/spec_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "common/input_error.h"

namespace rheo {
namespace {

void require_regular_file(const struct stat& info, const std::string& path) {
  if (S_ISDIR(info.st_mode)) throw InputError("spec", path, "is a directory, not a spec file");
  if (!S_ISREG(info.st_mode)) {
    throw InputError("spec", path,
                     "is not a regular file (a device, FIFO or socket); a spec is a JSON "
                     "file");
  }
  if (info.st_size > static_cast<off_t>(kMaxSpecBytes)) {
    throw InputError("spec", path,
                     fmt::format("spec file has {} bytes, more than the limit of {} MiB",
                                 info.st_size, kMaxSpecBytes >> 20));
  }
}

}  // namespace

std::string read_spec_file(const std::string& path) {
  // stat before open: opening a FIFO without O_NONBLOCK waits for a writer.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) {
      throw InputError("spec", path, "spec file does not exist");
    }
    throw InputError("spec", path,
                     fmt::format("spec file cannot be opened: {}", std::strerror(errno)));
  }
  require_regular_file(info, path);
  // O_NONBLOCK too, and the check again on what was opened: the path may have been
  // replaced between the two.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError("spec", path,
                     fmt::format("spec file cannot be opened: {}", std::strerror(errno)));
  }
  std::string text;
  try {
    if (::fstat(fd, &info) != 0) {
      throw InputError("spec", path,
                       fmt::format("spec file cannot be read: {}", std::strerror(errno)));
    }
    require_regular_file(info, path);
    // Up to one byte past the limit: a file may grow after fstat (or, like files under
    // /proc, report a size of 0).
    char buffer[1 << 16];
    while (text.size() <= kMaxSpecBytes) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        throw InputError("spec", path,
                         fmt::format("spec file cannot be read: {}", std::strerror(errno)));
      }
      if (n == 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
    }
    if (text.size() > kMaxSpecBytes) {
      throw InputError("spec", path,
                       fmt::format("spec file has more than the limit of {} MiB",
                                   kMaxSpecBytes >> 20));
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  // The UTF-8 byte order mark some editors write: not part of the JSON text.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  return text;
}

}  // namespace rheo
