#include "lammps/fix_stop_on_signal.h"

#include "comm.h"
#include "error.h"
#include "timer.h"
#include "update.h"
#include "utils.h"

#include "lammps/stop_request.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixStopOnSignal::FixStopOnSignal(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 4) error->all(FLERR, "Illegal fix rheo/stop_on_signal command: expected N");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Illegal fix rheo/stop_on_signal N: must be positive");
}

int FixStopOnSignal::setmask()
{
  return END_OF_STEP;
}

Fix *FixStopOnSignal::creator(LAMMPS *lmp, int narg, char **arg)
{
  return new FixStopOnSignal(lmp, narg, arg);
}

void FixStopOnSignal::end_of_step()
{
  // A signal reaches the ranks at different moments: the largest number wins, so every
  // rank stops at the same step (a signal number, not a count, so max is well defined).
  int local = rheo::local_stop_signal();
  int global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, world);
  if (global == 0) return;
  if (stop_signal_ == 0) {
    stop_signal_ = global;
    stop_step_ = update->ntimestep;
    rheo::request_stop(global);
    if (comm->me == 0)
      utils::logmesg(lmp, "fix rheo/stop_on_signal: signal {} received, the run ends at step {}\n",
                     global, stop_step_);
  }
  timer->force_timeout();
}
