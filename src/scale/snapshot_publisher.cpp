#include "scale/snapshot_publisher.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "store/sqlite_connection.h"

namespace fs = std::filesystem;

namespace rheo {
namespace {

// fsync (fdatasync for a file) of path, or an exception naming it.
void sync_path(const std::string& path, bool directory) {
  const int fd = open(path.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDWR) | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error("cannot open " + path + " to sync it: " + std::strerror(errno));
  const int rc = directory ? fsync(fd) : fdatasync(fd);
  const int err = errno;
  close(fd);
  if (rc != 0) throw std::runtime_error("cannot sync " + path + ": " + std::strerror(err));
}

}  // namespace

SnapshotPublisher::SnapshotPublisher(const std::string& live, const std::string& published)
    : live_(std::make_unique<sqlite::Connection>(live, SQLITE_OPEN_READONLY)),
      published_(published) {
  sqlite3_busy_timeout(live_->handle(), 30000);
  // VACUUM INTO syncs its output (and a journal of it) at this connection's level: four
  // syncs for a file nobody reads before it is complete. One fdatasync of the finished
  // file before the rename gives the same guarantee.
  live_->exec("PRAGMA synchronous = OFF");
}

SnapshotPublisher::~SnapshotPublisher() = default;

void SnapshotPublisher::publish() {
  const std::string partial = published_ + ".partial";
  std::error_code ec;
  fs::remove(partial, ec);
  // The output of VACUUM INTO is in rollback-journal mode even when the live database is
  // in WAL mode (tests/test_snapshot_publisher.cpp checks the header): readers of the
  // shared copy need no -wal or -shm file next to it.
  auto vacuum = live_->prepare("VACUUM INTO ?");
  vacuum.bind(1, partial);
  vacuum.run();
  sync_path(partial, false);
  fs::rename(partial, published_);
  const fs::path dir = fs::path(published_).parent_path();
  sync_path(dir.empty() ? "." : dir.string(), true);
  ++count_;
}

}  // namespace rheo
