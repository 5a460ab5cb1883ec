#include "run/worker_process.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <signal.h>
#include <pthread.h>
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
// outer job. They are left out of the worker's environment; the worker starts as a
// singleton or under its own mpirun.
bool outer_mpi_variable(const char* entry) {
  for (const char* prefix : {"OMPI_", "PMIX_", "PRTE_", "OPAL_"})
    if (std::strncmp(entry, prefix, std::strlen(prefix)) == 0) return true;
  return false;
}

// What the child of clone() gets. It shares the orchestrator's memory until execve
// (CLONE_VM | CLONE_VFORK, as posix_spawn does; a fork copied the page tables and made
// the orchestrator take a copy-on-write fault on every page it wrote afterwards), so it
// only makes system calls: no allocation, no stdio, no locks.
struct ChildSetup {
  const char* path;
  char* const* argv;
  char* const* envp;
  const char* output_file;
  pid_t parent;
  sigset_t parent_mask;
  int exec_errno = 0;  // set by the child when execve failed
};

int start_child(void* arg) {
  auto* setup = static_cast<ChildSetup*>(arg);
  // Signals were blocked around clone(): reset the orchestrator's handlers (this child has
  // its own table, no CLONE_SIGHAND) before unblocking, so that none runs in it.
  for (int sig = 1; sig < NSIG; ++sig) {
    struct sigaction current {};
    if (sigaction(sig, nullptr, &current) != 0) continue;
    if (current.sa_handler != SIG_IGN && current.sa_handler != SIG_DFL) {
      struct sigaction reset {};
      reset.sa_handler = SIG_DFL;
      sigaction(sig, &reset, nullptr);
    }
  }
  // Own process group, so that a terminal's Ctrl-C reaches the orchestrator first and it
  // can record the interruption; mpirun's children follow the group.
  setpgid(0, 0);
  // A worker must not outlive its orchestrator (kill -9, scheduler preemption): the next
  // run retries the point in the same folder, and an orphan would write there too.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != setup->parent) _exit(127);
  const int fd = open(setup->output_file, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);  // dup2 clears close-on-exec on the copies
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  sigprocmask(SIG_SETMASK, &setup->parent_mask, nullptr);
  execve(setup->path, setup->argv, setup->envp);
  setup->exec_errno = errno;
  _exit(127);
}

// The child's stack: workers are started one at a time, by one thread.
alignas(64) char g_child_stack[64 * 1024];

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
  std::vector<char*> envp;
  for (char** e = environ; e && *e; ++e)
    if (!outer_mpi_variable(*e)) envp.push_back(*e);
  envp.push_back(nullptr);

  ChildSetup setup{argv[0], argv.data(), envp.data(), output_file.c_str(), getpid(), {}};
  sigset_t all;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &setup.parent_mask);
  // Returns once the child has called execve (or exited): CLONE_VFORK.
  const pid_t pid = clone(start_child, g_child_stack + sizeof(g_child_stack),
                          CLONE_VM | CLONE_VFORK | SIGCHLD, &setup);
  const int clone_errno = errno;
  pthread_sigmask(SIG_SETMASK, &setup.parent_mask, nullptr);
  if (pid < 0)
    throw std::runtime_error(fmt::format("clone failed: {}", std::strerror(clone_errno)));
  if (setup.exec_errno != 0) {  // the child has exited with 127; say why where it would have
    const int fd = open(output_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const std::string text =
          fmt::format("cannot start {}: {}\n", argv[0], std::strerror(setup.exec_errno));
      [[maybe_unused]] const auto n = write(fd, text.data(), text.size());
      close(fd);
    }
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

void WorkerProcess::terminate() { ::kill(-pid_, SIGTERM); }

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
