#include "lammps/stop_request.h"

#include <csignal>
#include <initializer_list>

namespace rheo {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void record_stop(int signal) { g_stop_signal = signal; }

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = record_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int signal : {SIGTERM, SIGINT, SIGHUP}) sigaction(signal, &action, nullptr);
}

int local_stop_signal() { return g_stop_signal; }

void request_stop(int signal) { g_stop_signal = signal; }

}  // namespace rheo
