/* ----------------------------------------------------------------------
   fix rheo/control: a rheometer's box. Shears the box in xy at an imposed rate or at the
   rate that holds a target shear stress, and optionally moves the y extent (the gradient
   direction) to hold a target particle pressure P_yy (docs/control.md).

     fix ID all rheo/control every N stress_compute CID keyword args ...

       N = update the controller every N steps (the box moves every step)
       CID = a `compute pressure NULL pair`: sigma_xy = -P_xy and P_yy are read from it,
             at the control steps only
       keyword = rate or stress (exactly one), pressure (optional)
         rate R                      constant shear rate R (1/time): d(xy)/dt = R L_y
         stress S R0 T Rmax Rarrest  hold sigma_xy = S (> 0), starting at rate R0, time
                                     constant T, rate cap Rmax, arrest below Rarrest
         pressure P T Emax phi_max   hold P_yy = P (> 0) by changing L_y, time constant
                                     T, |d ln L_y / dt| <= Emax, volume fraction kept in
                                     [0.05, phi_max]

   Shears the box as `fix deform 1 xy erate R remap v` does: domain->h_rate[5] and
   h_ratelo carry the rate (lubricate/bmpoly's imposed flow, remapped and ghost
   velocities), the tilt flips as with `flip yes`. At a constant rate with no pressure
   target the box, and so the run, is fix deform's bit for bit. The y extent moves as
   `fix deform y trate ... remap x` would for y alone: the positions are remapped
   affinely, h_rate[1] stays 0 (no dilational flow: docs/control.md).

   Output (global vector, intensive, every step): [1] shear rate, [2] strain rate of
   L_y, [3] volume fraction, [4] status (0 running, 1 arrested, 2 unreachable: rate
   at its cap, 3 volume fraction out of bounds), [5] shear strain since the fix was
   defined. A status other than 0 ends the run as `fix halt ... error soft` does.
   Restart: the controller's state (rate, strain rate, strain, time at the cap, status).

   Registered at run time by rheo::register_styles().
------------------------------------------------------------------------- */

#ifndef RHEO_FIX_RHEO_CONTROL_H
#define RHEO_FIX_RHEO_CONTROL_H

#include <string>

#include "fix.h"
#include "lammps/control_law.h"

namespace LAMMPS_NS {

class FixRheoControl : public Fix {
 public:
  FixRheoControl(class LAMMPS *, int, char **);
  ~FixRheoControl() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_exchange() override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  static Fix *creator(LAMMPS *lmp, int narg, char **arg);

 private:
  // The box moves from a segment's start in closed form, as fix deform's does from its
  // run's start; a segment starts at each run's init and at each controller update.
  struct Segment {
    bigint start_step = 0, horizon_step = 0;    // fix deform's beginstep, endstep
    double tilt = 0, tilt_stop = 0;             // xy at the start; at the horizon if eps = 0
    double ylo = 0, yhi = 0;                    // y bounds at the start
  };

  void start_segment(bigint step, bigint horizon);
  void move_box(bigint step);
  void control(bigint step);
  bigint next_control_step(bigint step) const;
  double volume_fraction() const;
  bool controls() const { return stress_mode_ || pressure_mode_; }

  int control_every_ = 1;
  std::string compute_id_;
  class Compute *pressure_compute_ = nullptr;
  class Irregular *irregular_ = nullptr;

  bool stress_mode_ = false, pressure_mode_ = false;
  rheo::control::StressTarget stress_target_{};
  rheo::control::PressureTarget pressure_target_{};

  double rate_ = 0;            // shear rate gamma_dot
  double eps_yy_ = 0;          // d ln L_y / dt
  double strain_ = 0;          // accumulated shear strain
  double time_at_cap_ = 0;
  int status_ = rheo::control::kRunning;
  bool status_logged_ = false;

  double particle_volume_ = 0;
  bigint last_control_step_ = 0;
  Segment segment_;

  int flip_ = 0, flipxy_ = 0;
  double tilt_flip_ = 0;
};

}  // namespace LAMMPS_NS

#endif
