#pragma once
// What the rheometer held during one run, as the analysis needs it (docs/analysis.md,
// "Controlled runs"): the mode, the imposed (or, under stress control, nominal) shear rate,
// the target of the controlled stress, and the volume fraction of a fixed-volume run.
#include <cmath>

#include "spec/control_mode.h"

namespace rheo::analysis {

struct RunControl {
  ControlMode mode = ControlMode::rate;
  // rate, pressure: the imposed shear rate. stress: the nominal rate gdot_sigma = S / eta_f
  // (the rate scale of the stress numbers), used only for a sample without its own strain.
  double shear_rate = 0;
  // stress: the target shear stress S = sigma_xy; pressure: the target P_yy (LAMMPS units,
  // P_yy positive in compression). rate: NaN. Recorded with the analysis, not used in it.
  double target = NAN;
  // The volume fraction of a fixed-volume run (rate, stress), reported as the run's phi
  // with zero error; NaN = not known. Pressure mode measures it and ignores this.
  double volume_fraction = NAN;
};

}  // namespace rheo::analysis
