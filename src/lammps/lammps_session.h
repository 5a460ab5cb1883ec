#pragma once
// Thin shell around LAMMPS's C++ library API. Debian's LAMMPS has no exceptions: any
// LAMMPS error ends the calling process, which is why campaign points run in workers.
#include <mpi.h>

#include <string>
#include <vector>

namespace rheo {

// One LAMMPS stage: an input file run in a fresh instance with our styles registered,
// logging to log_file (both paths relative to the current directory).
struct LammpsStage {
  std::string input_file;
  std::string log_file;
};

// One LAMMPS instance with our styles registered, logging to log_file: a thin shell for
// workers that drive a stage command by command (chunked shear runs, checks after a run).
class LammpsInstance {
 public:
  LammpsInstance(const std::string& log_file, MPI_Comm comm);
  ~LammpsInstance();
  LammpsInstance(const LammpsInstance&) = delete;
  LammpsInstance& operator=(const LammpsInstance&) = delete;

  void file(const std::string& input_file);  // like -in
  void command(const std::string& line);      // one command, e.g. "run 1000 pre no post no"
  // Runs input_file like file(), with `fix rheo_stop all rheo/stop_on_signal check_every`
  // added before its last `run` command, so that a stop signal ends that run and any later
  // one at a step that is a multiple of check_every (docs/scaling.md).
  void file_stopping_on_signal(const std::string& input_file, long long check_every);
  // The signal that ended a run of this instance early (file_stopping_on_signal), 0 if none.
  int stopped_by_signal() const;
  // Global scalar of a compute, evaluated now (call after a run that used it).
  double compute_scalar(const std::string& id);
  // Element `index` (0-based) of a fix's global vector; NaN when there is no such fix.
  double fix_vector(const std::string& id, int index);
  long long current_step() const;
  void flush_log();  // the log file's buffered text, so the worker can read it back

 private:
  void* lmp_;  // LAMMPS_NS::LAMMPS*
};

// Runs the stages in order on comm, each in its own LAMMPS instance.
void run_lammps_stages(const std::vector<LammpsStage>& stages, MPI_Comm comm);

// `rheo-campaign lmp ...`: behaves like Debian's lmp binary (-in, -log, -screen, -var,
// stdin when no -in), with our styles registered. Initialises and finalises MPI.
int lmp_main(int argc, char** argv);

}  // namespace rheo
