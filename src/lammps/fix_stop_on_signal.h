/* ----------------------------------------------------------------------
   fix rheo/stop_on_signal: ends a run cleanly when the worker got SIGTERM, SIGINT or
   SIGHUP (Slurm's time limit, the orchestrator's stop), so that a restart file can be
   written and a rerun continues the point (docs/scaling.md).

     fix ID group rheo/stop_on_signal N

   Registered at run time by rheo::register_styles(); the worker adds it before the shear
   run's `run` command, so the rendered inputs stay the seed's.
------------------------------------------------------------------------- */

#ifndef RHEO_FIX_STOP_ON_SIGNAL_H
#define RHEO_FIX_STOP_ON_SIGNAL_H

#include "fix.h"

namespace LAMMPS_NS {

// Every N steps, asks all ranks whether a stop signal has arrived (rheo::local_stop_signal)
// and, if one has on any rank, ends the run at this step the way `fix halt ... error soft`
// does (the timer's forced timeout). With N the thermo interval the run ends on a thermo
// row, so a restart file written there continues the same sampling grid. Later runs of
// the same instance end at once; the worker writes the restart file and exits.
class FixStopOnSignal : public Fix {
 public:
  FixStopOnSignal(class LAMMPS *, int, char **);
  int setmask() override;
  void end_of_step() override;

  static Fix *creator(LAMMPS *lmp, int narg, char **arg);

  // The signal that stopped a run of this instance and the step it stopped at; 0 if none.
  int stop_signal() const { return stop_signal_; }
  bigint stop_step() const { return stop_step_; }

 private:
  int stop_signal_ = 0;
  bigint stop_step_ = 0;
};

}  // namespace LAMMPS_NS

#endif
