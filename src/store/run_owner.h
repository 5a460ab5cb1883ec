#pragma once
// Which process owns a 'running' row: the orchestrator that will finish or fail it.
// A row whose owner is gone (killed orchestrator, reboot) is abandoned and may be rerun.
#include <cstdint>
#include <optional>
#include <string>

namespace rheo {

struct RunOwner {
  std::string host;
  std::int64_t pid = 0;
  // "<boot id>/<start time in clock ticks>" of pid (Linux /proc), so that a pid reused by
  // another process, or the same pid after a reboot, is not mistaken for the owner.
  // Empty when unknown; then only the pid is checked.
  std::string process_start;

  static RunOwner current_process();
  bool operator==(const RunOwner& other) const {
    return host == other.host && pid == other.pid && process_start == other.process_start;
  }
};

// true/false on this host; empty for an owner on another host (cannot be checked here).
std::optional<bool> owner_alive(const RunOwner& owner);

}  // namespace rheo
