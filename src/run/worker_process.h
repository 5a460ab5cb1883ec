#pragma once
// A child process running `rheo-campaign worker DIR` (optionally under mpirun). LAMMPS
// exits its process on any error, so each point gets its own: a failed point ends only
// its worker, and the orchestrator reads why from the exit status and the LAMMPS log.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace rheo {

struct WorkerExit {
  bool exited_normally = false;  // exit() rather than a signal
  int exit_code = 0;
  int signal = 0;
  std::string describe() const;  // "exit status 1", "killed by signal 9 (Killed)"
};

class WorkerProcess {
 public:
  // Starts `command...` with stdout/stderr appended to output_file (worker.out).
  static WorkerProcess start(const std::vector<std::string>& command,
                             const std::string& output_file);
  pid_t pid() const { return pid_; }
  // Non-blocking: the exit once the process has ended, nothing while it runs.
  std::optional<WorkerExit> poll();
  WorkerExit wait();
  void kill_now();
  // SIGTERM to the worker's process group: it ends its run at the next thermo row and
  // writes a restart file (src/cli/worker_command.cpp).
  void terminate();

 private:
  explicit WorkerProcess(pid_t pid) : pid_(pid) {}
  static WorkerExit decode(int status);
  pid_t pid_;
};

// The command that runs one point: `rheo-campaign-lammps worker DIR`, under mpirun when
// the point uses more than one rank.
std::vector<std::string> worker_command(const std::string& lammps_executable,
                                        const std::string& point_dir, int ranks);

// Absolute path of the running executable (/proc/self/exe).
std::string self_executable_path();

// rheo-campaign-lammps in the folder of the running executable: the one that links LAMMPS
// and runs `worker` and `lmp` (src/lammps_main.cpp).
std::string lammps_executable_path();

}  // namespace rheo
