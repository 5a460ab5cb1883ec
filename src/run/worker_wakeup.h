#pragma once
// How the orchestrator sleeps between events without polling: SIGCHLD (a worker ended),
// SIGINT, SIGTERM and SIGHUP (stop) each write a byte to a pipe (the self-pipe trick), and wait()
// blocks in poll() on it until one arrives or the timeout (the next heartbeat) passes. A
// signal that lands between the caller's last check and poll() leaves its byte in the
// pipe, so it is never missed. Before this, the orchestrator woke every 20 ms to waitpid
// each worker (~500 wake-ups for a 10 s point) and noticed an exit up to 20 ms late.
// One instance at a time; the previous handlers are restored on destruction.
#include <chrono>
#include <csignal>

namespace rheo {

class WorkerWakeup {
 public:
  WorkerWakeup();
  ~WorkerWakeup();
  WorkerWakeup(const WorkerWakeup&) = delete;
  WorkerWakeup& operator=(const WorkerWakeup&) = delete;

  // Returns when a SIGCHLD or a stop signal has arrived since the last call, or after
  // timeout; drains the pipe.
  void wait(std::chrono::milliseconds timeout);
  // The stop signal (SIGINT, SIGTERM or SIGHUP) received since construction, 0 if none.
  int stop_signal() const;

 private:
  struct sigaction old_child_ {}, old_int_ {}, old_term_ {}, old_hup_ {};
};

}  // namespace rheo
