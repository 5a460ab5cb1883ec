#include "store/run_owner.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace rheo {
namespace {

std::string host_name() {
  std::vector<char> buffer(256, '\0');
  if (gethostname(buffer.data(), buffer.size() - 1) != 0) return "unknown";
  return buffer.data();
}

std::string read_first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

struct ProcStat {
  char state = '?';
  std::string start_ticks;
};

// /proc/<pid>/stat: "pid (comm) state ppid ... starttime(22) ..."; comm may hold spaces.
std::optional<ProcStat> proc_stat(std::int64_t pid) {
  const std::string line = read_first_line("/proc/" + std::to_string(pid) + "/stat");
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 1));
  ProcStat stat;
  fields >> stat.state;
  std::string field;
  for (int index = 4; index <= 22 && fields >> field; ++index) {
    if (index == 22) stat.start_ticks = field;
  }
  if (stat.start_ticks.empty()) return std::nullopt;
  return stat;
}

std::string start_token(std::int64_t pid) {
  const std::string boot_id = read_first_line("/proc/sys/kernel/random/boot_id");
  const auto stat = proc_stat(pid);
  if (boot_id.empty() || !stat) return "";
  return boot_id + "/" + stat->start_ticks;
}

}  // namespace

RunOwner RunOwner::current_process() {
  const auto pid = static_cast<std::int64_t>(getpid());
  return RunOwner{host_name(), pid, start_token(pid)};
}

std::optional<bool> owner_alive(const RunOwner& owner) {
  if (owner.host != host_name()) return std::nullopt;
  if (owner.pid <= 0 || owner.pid > std::numeric_limits<pid_t>::max()) return false;
  if (kill(static_cast<pid_t>(owner.pid), 0) != 0 && errno != EPERM) return false;
  // kill() also succeeds for a zombie, a killed child nobody has waited for yet.
  const auto stat = proc_stat(owner.pid);
  if (stat && stat->state == 'Z') return false;
  if (!owner.process_start.empty()) {
    const std::string now = start_token(owner.pid);
    if (!now.empty() && now != owner.process_start) return false;  // pid reused
  }
  return true;
}

}  // namespace rheo
