#pragma once
// A stop asked for by a signal (SIGTERM from Slurm at its time limit or from the
// orchestrator, SIGINT, SIGHUP). The worker's handler only records it; LAMMPS acts on it
// at the next check of fix rheo/stop_on_signal, on every rank at the same step.
namespace rheo {

// Installs the handler for SIGTERM, SIGINT and SIGHUP in this process.
void install_stop_handlers();

// The signal received since install_stop_handlers() on this rank, 0 if none.
int local_stop_signal();

// Marks a stop as asked for (as a signal would): for tests, and for a rank that learnt of
// a stop from another.
void request_stop(int signal);

}  // namespace rheo
