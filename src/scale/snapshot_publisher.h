#pragma once
// Publishing a task database (docs/scaling.md): a consistent snapshot of the live
// database on the local disk, written to PUBLISHED.partial, made durable and renamed over
// PUBLISHED, so readers on the shared file system see the previous or the next complete
// file, never a partial one. A task's live copy (rollback journal in memory, written only
// by its orchestrator, published between transactions) is copied byte for byte: no SQLite
// connection, no schema to parse or re-create (VACUUM INTO did both, twice per point).
// A database in WAL mode or with a journal file next to it is copied by VACUUM INTO
// through one kept read-only connection.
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

  // Copy the live database to the .partial file (bytes, or VACUUM INTO: a rollback-journal
  // database either way, no -wal to go with it), fdatasync it, rename it over the
  // published path, fsync the folder. Call it between transactions of the live database.
  void publish();
  int count() const { return count_; }  // snapshots published so far

 private:
  bool copy_file_snapshot(const std::string& partial);  // false: not a self-contained file
  void vacuum_snapshot(const std::string& partial);

  std::string live_path_;
  std::unique_ptr<sqlite::Connection> live_;  // for VACUUM INTO, opened when first needed
  std::string published_;
  int count_ = 0;
};

}  // namespace rheo
