#pragma once
// Publishing a task database (docs/scaling.md): a consistent snapshot of the live
// database on the local disk, written to PUBLISHED.partial, made durable and renamed over
// PUBLISHED, so readers on the shared file system see the previous or the next complete
// file, never a partial one. One publisher keeps one read-only connection to the live
// database for all its snapshots (opening one and reading its schema each time cost more
// than the copy of a small task database).
#include <memory>
#include <string>

namespace rheo {

namespace sqlite {
class Connection;
}

class SnapshotPublisher {
 public:
  SnapshotPublisher(const std::string& live, const std::string& published);
  ~SnapshotPublisher();
  SnapshotPublisher(const SnapshotPublisher&) = delete;
  SnapshotPublisher& operator=(const SnapshotPublisher&) = delete;

  // VACUUM INTO the .partial file (a rollback-journal database, no -wal to go with it),
  // fdatasync it, rename it over the published path, fsync the folder.
  void publish();
  int count() const { return count_; }  // snapshots published so far

 private:
  std::unique_ptr<sqlite::Connection> live_;
  std::string published_;
  int count_ = 0;
};

}  // namespace rheo
