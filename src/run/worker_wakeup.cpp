#include "run/worker_wakeup.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rheo {
namespace {

int g_pipe[2] = {-1, -1};
std::atomic<int> g_stop{0};

extern "C" void on_signal(int signal) {
  const int saved = errno;  // a handler must not change errno under the interrupted code
  if (signal == SIGINT || signal == SIGTERM || signal == SIGHUP) g_stop = signal;
  const char byte = 1;
  [[maybe_unused]] const auto n = write(g_pipe[1], &byte, 1);  // full pipe: a byte is there
  errno = saved;
}

void install(int signal, struct sigaction& old) {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  // Other system calls of the orchestrator (writes, waitpid) resume after the handler;
  // poll() never does, which is what wakes wait().
  action.sa_flags = SA_RESTART | (signal == SIGCHLD ? SA_NOCLDSTOP : 0);
  sigaction(signal, &action, &old);
}

}  // namespace

WorkerWakeup::WorkerWakeup() {
  // Close-on-exec: workers must not inherit the pipe. Non-blocking: the handler never waits.
  if (pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  g_stop = 0;
  install(SIGCHLD, old_child_);
  install(SIGINT, old_int_);
  install(SIGTERM, old_term_);
  install(SIGHUP, old_hup_);  // a closed terminal
}

WorkerWakeup::~WorkerWakeup() {
  sigaction(SIGCHLD, &old_child_, nullptr);
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGHUP, &old_hup_, nullptr);
  close(g_pipe[0]);
  close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
}

void WorkerWakeup::wait(std::chrono::milliseconds timeout) {
  pollfd fd{g_pipe[0], POLLIN, 0};
  const int ms = static_cast<int>(std::max<std::chrono::milliseconds::rep>(0, timeout.count()));
  poll(&fd, 1, ms);  // EINTR (a signal arrived) is a wake-up like any other
  char buffer[64];
  while (read(g_pipe[0], buffer, sizeof(buffer)) > 0) {
  }
}

int WorkerWakeup::stop_signal() const { return g_stop.load(); }

}  // namespace rheo
