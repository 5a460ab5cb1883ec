#include "run/worker_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

extern char** environ;

namespace rheo {
namespace {

// A worker must never join the MPI job of its orchestrator: under `mpirun -np K
// rheo-campaign run` (ensemble mode) the orchestrator inherits Open MPI's and PMIx's
// variables, which would make each worker's MPI_Init (or its own mpirun) attach to the
// outer job. Remove them; the worker starts as a singleton or under its own mpirun.
void forget_outer_mpi_job() {
  std::vector<std::string> names;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    for (const char* prefix : {"OMPI_", "PMIX_", "PRTE_", "OPAL_"}) {
      if (entry.rfind(prefix, 0) == 0) {
        names.push_back(entry.substr(0, entry.find('=')));
        break;
      }
    }
  }
  for (const auto& name : names) unsetenv(name.c_str());
}

}  // namespace

std::string WorkerExit::describe() const {
  if (exited_normally) return fmt::format("exit status {}", exit_code);
  return fmt::format("killed by signal {} ({})", signal, strsignal(signal));
}

WorkerProcess WorkerProcess::start(const std::vector<std::string>& command,
                                   const std::string& output_file) {
  std::vector<char*> argv;
  for (const auto& arg : command) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
  if (pid == 0) {
    // Own process group, so that a terminal's Ctrl-C reaches the orchestrator first and it
    // can record the interruption; mpirun's children follow the group.
    setpgid(0, 0);
    // A worker must not outlive its orchestrator (kill -9, scheduler preemption): the next
    // run retries the point in the same folder, and an orphan would write there too.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    forget_outer_mpi_job();
    const int fd = open(output_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  return WorkerProcess(pid);
}

WorkerExit WorkerProcess::decode(int status) {
  WorkerExit exit;
  if (WIFEXITED(status)) {
    exit.exited_normally = true;
    exit.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    exit.signal = WTERMSIG(status);
  }
  return exit;
}

std::optional<WorkerExit> WorkerProcess::poll() {
  int status = 0;
  const pid_t done = waitpid(pid_, &status, WNOHANG);
  if (done == 0) return std::nullopt;
  if (done < 0) throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
  return decode(status);
}

WorkerExit WorkerProcess::wait() {
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
  }
  return decode(status);
}

void WorkerProcess::kill_now() { ::kill(-pid_, SIGKILL); }

std::vector<std::string> worker_command(const std::string& lammps_executable,
                                        const std::string& point_dir, int ranks) {
  if (ranks <= 1) return {lammps_executable, "worker", point_dir};
  return {"/usr/bin/mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
          std::to_string(ranks), lammps_executable, "worker", point_dir};
}

std::string self_executable_path() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  buffer[n] = '\0';
  return buffer;
}

std::string lammps_executable_path() {
  const std::string self = self_executable_path();
  return self.substr(0, self.rfind('/') + 1) + "rheo-campaign-lammps";
}

}  // namespace rheo
