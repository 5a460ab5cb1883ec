#include "scale/snapshot_publisher.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "store/sqlite_connection.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

std::runtime_error io_error(const std::string& what, const std::string& path, int err) {
  return std::runtime_error(what + " " + path + ": " + std::strerror(err));
}

// fsync of a folder, or an exception naming it.
void sync_directory(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw io_error("cannot open", path + " to sync it", errno);
  const int rc = fsync(fd);
  const int err = errno;
  close(fd);
  if (rc != 0) throw io_error("cannot sync", path, err);
}

// Closes fd on every path out of a scope.
struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) close(fd);
  }
};

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

// A rollback-journal database with no journal or WAL file next to it: its file alone is
// the committed database, so a byte copy of it is a complete snapshot. Bytes 18 and 19
// of the header are 1 for a rollback journal, 2 for WAL.
bool self_contained_rollback_file(const std::string& path, int fd, off_t size) {
  if (size < 100 || exists(path + "-wal") || exists(path + "-journal")) return false;
  unsigned char header[20];
  if (pread(fd, header, sizeof(header), 0) != static_cast<ssize_t>(sizeof(header))) return false;
  return std::memcmp(header, "SQLite format 3", 16) == 0 && header[18] == 1 && header[19] == 1;
}

// Copies `size` bytes of in to out (copy_file_range; read/write where the two file
// systems do not support it).
void copy_bytes(int in, int out, off_t size, const std::string& out_path) {
  off_t done = 0;
  while (done < size) {
    const ssize_t n = copy_file_range(in, nullptr, out, nullptr,
                                      static_cast<std::size_t>(size - done), 0);
    if (n > 0) {
      done += n;
      continue;
    }
    if (n == 0) break;  // the file got shorter: it cannot, it is ours
    if (errno == EINTR) continue;
    if (errno != EXDEV && errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
      throw io_error("cannot write", out_path, errno);
    char buffer[1 << 16];
    for (;;) {
      const ssize_t r = read(in, buffer, sizeof(buffer));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) throw io_error("cannot read the live copy for", out_path, errno);
      if (r == 0) return;
      for (ssize_t w = 0; w < r;) {
        const ssize_t k = write(out, buffer + w, static_cast<std::size_t>(r - w));
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) throw io_error("cannot write", out_path, errno);
        w += k;
      }
    }
  }
  if (done != size) throw std::runtime_error("short copy of the live database to " + out_path);
}

}  // namespace

SnapshotPublisher::SnapshotPublisher(const std::string& live, const std::string& published)
    : live_path_(live), published_(published) {}

SnapshotPublisher::~SnapshotPublisher() = default;

void SnapshotPublisher::publish() {
  const std::string partial = published_ + ".partial";
  std::error_code ec;
  fs::remove(partial, ec);
  if (!copy_file_snapshot(partial)) vacuum_snapshot(partial);
  fs::rename(partial, published_);
  const fs::path dir = fs::path(published_).parent_path();
  sync_directory(dir.empty() ? "." : dir.string());
  ++count_;
}

bool SnapshotPublisher::copy_file_snapshot(const std::string& partial) {
  // The live copy of a task is written only by this process, and publish() is called
  // between its transactions: the file holds exactly the last commit. (Closing `in` drops
  // this process's POSIX locks on the file; SQLite holds none between transactions.)
  FileDescriptor in{open(live_path_.c_str(), O_RDONLY | O_CLOEXEC)};
  if (in.fd < 0) return false;
  struct stat st {};
  if (fstat(in.fd, &st) != 0 || !self_contained_rollback_file(live_path_, in.fd, st.st_size))
    return false;
  FileDescriptor out{open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (out.fd < 0) throw io_error("cannot create", partial, errno);
  copy_bytes(in.fd, out.fd, st.st_size, partial);
  if (fdatasync(out.fd) != 0) throw io_error("cannot sync", partial, errno);
  const int fd = out.fd;
  out.fd = -1;
  if (close(fd) != 0) throw io_error("cannot write", partial, errno);
  return true;
}

void SnapshotPublisher::vacuum_snapshot(const std::string& partial) {
  if (!live_) {
    live_ = std::make_unique<sqlite::Connection>(live_path_, SQLITE_OPEN_READONLY);
    sqlite3_busy_timeout(live_->handle(), 30000);
    // VACUUM INTO syncs its output (and a journal of it) at this connection's level: four
    // syncs for a file nobody reads before it is complete. One fdatasync of the finished
    // file before the rename gives the same guarantee.
    live_->exec("PRAGMA synchronous = OFF");
  }
  // The output of VACUUM INTO is in rollback-journal mode even when the live database is
  // in WAL mode (tests/test_snapshot_publisher.cpp checks the header): readers of the
  // shared copy need no -wal or -shm file next to it.
  auto vacuum = live_->prepare("VACUUM INTO ?");
  vacuum.bind(1, partial);
  vacuum.run();
  FileDescriptor out{open(partial.c_str(), O_RDWR | O_CLOEXEC)};
  if (out.fd < 0) throw io_error("cannot open", partial + " to sync it", errno);
  if (fdatasync(out.fd) != 0) throw io_error("cannot sync", partial, errno);
}

}  // namespace rheo
