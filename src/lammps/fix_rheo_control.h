/* ----------------------------------------------------------------------
   fix rheo/control: a rheometer's box. Shears the box in xy at an imposed rate, at the
   rate that holds a target shear stress, or in an oscillation of imposed strain, and
   optionally moves the y extent (the gradient direction) to hold a target particle
   pressure P_yy (docs/control.md).

     fix ID all rheo/control every N stress_compute CID keyword args ...

       N = update the controller every N steps (the box moves every step)
       CID = a `compute pressure NULL pair`: sigma_xy = -P_xy and P_yy are read from it,
             at the control steps only
       keyword = rate, stress or oscillate (exactly one), pressure, steps,
                 volume_fraction (optional)
         rate R                      constant shear rate R (1/time): d(xy)/dt = R L_y
         stress S R0 T Rmax Rarrest  hold sigma_xy = S (> 0), starting at rate R0, time
                                     constant T, rate cap Rmax, arrest below Rarrest
         oscillate G0 W              shear strain G0 sin(W (t - t0)) (G0, W > 0), t the
                                     simulation time, t0 the time the fix was defined
                                     (kept through restarts); not with pressure or steps
         pressure P T Emax phi_max   hold P_yy = P (> 0) by changing L_y, time constant
                                     T, |d ln L_y / dt| <= Emax, volume fraction kept in
                                     [0.05, phi_max]
         steps n f_1 g_1 ... f_n g_n with rate or stress: segment k holds f_k R (f_k != 0,
                                     < 0 reverses) or f_k S (f_k > 0) until the path
                                     strain (integral of |rate| dt) in it reaches g_k > 0;
                                     the last target then stays
         volume_fraction PHI         with rate only: over each run, scale L_x, L_y, L_z
                                     about the box centre by exp(eps tau), eps =
                                     ln(phi0 / PHI) / (3 T), phi0 the volume fraction at
                                     the run's start, T the run's time, so that phi = PHI
                                     at its last step (PHI in (0.05, 0.74]); the strain
                                     xy / L_y still grows at R (warm starts)

   Shears the box as `fix deform 1 xy erate R remap v` does: domain->h_rate[5] and
   h_ratelo carry the rate (lubricate/bmpoly's imposed flow, remapped and ghost
   velocities), the tilt flips as with `flip yes`. At a constant rate with no pressure
   target the box, and so the run, is fix deform's bit for bit. The y extent moves as
   `fix deform y trate ... remap x` would for y alone: the positions are remapped
   affinely, h_rate[1] stays 0 (no dilational flow: docs/control.md). Under
   volume_fraction all three extents move so, h_rate[0..2] stay 0, h_rate[5] = R L_y.

   Output (global vector, intensive, every step): [1] shear rate, [2] strain rate of
   L_y (of each extent under volume_fraction), [3] volume fraction, [4] status (0
   running, 1 arrested, 2 unreachable: rate at its cap, 3 volume fraction out of
   bounds), [5] signed shear strain since the fix was defined, [6] step program
   segment (0-based; 0 without steps), [7] path strain (integral of |rate| dt) since
   the fix was defined. A status other than 0 ends the run as `fix halt ... error soft`
   does. Restart: the controller's state (rate, strain rate,
   strains, time at the cap, status, time since t0 and the tilt at t0, segment).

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
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};    // box bounds at the start
  };

  void start_segment(bigint step, bigint horizon);
  double segment_tilt(bigint step, double *lo, double *hi) const;
  void move_box(bigint step);
  void oscillate_box(bigint step);
  void set_tilt(double tilt, const double *lo, const double *hi);
  void next_program_segment(bigint step);
  double simulation_time(bigint step) const;
  double time_since_t0(bigint step) const;
  void control(bigint step);
  bigint next_control_step(bigint step) const;
  double volume_fraction() const;
  void sum_particle_volume();
  // The extents that move: y under pressure, x, y and z under volume_fraction.
  bool dilates() const { return (pressure_mode_ || volume_mode_) && eps_yy_ != 0.0; }
  int first_dilated() const { return volume_mode_ ? 0 : 1; }
  int last_dilated() const { return volume_mode_ ? 2 : 1; }
  bool controls() const { return stress_mode_ || pressure_mode_; }

  int control_every_ = 1;
  std::string compute_id_;
  class Compute *pressure_compute_ = nullptr;
  class Irregular *irregular_ = nullptr;

  bool stress_mode_ = false, pressure_mode_ = false, oscillate_mode_ = false;
  // volume_fraction: the target PHI, reached at each run's end by an isotropic strain.
  bool volume_mode_ = false;
  double target_phi_ = 0;
  rheo::control::StressTarget stress_target_{};
  rheo::control::PressureTarget pressure_target_{};

  // oscillate: strain amplitude G0 and angular frequency W; t0 and the tilt at t0.
  double amplitude_ = 0, omega_ = 0;
  // t0 is taken at the first run's init (anchored_); before it the time since t0 is
  // time_at_anchor_ (0, or the restart's). restored_: tilt_t0_ came from a restart.
  double t0_ = 0, tilt_t0_ = 0, time_at_anchor_ = 0;
  bool anchored_ = false, restored_ = false;
  // steps: the program, the base target it multiplies, where it stands.
  rheo::control::StepProgram program_;
  double base_rate_ = 0, base_stress_ = 0;
  rheo::control::StepPosition position_;

  double rate_ = 0;            // shear rate gamma_dot
  double eps_yy_ = 0;          // d ln L_y / dt (and of L_x, L_z under volume_fraction)
  double strain_ = 0;          // signed shear strain, integral of the rate
  double path_strain_ = 0;     // integral of |rate| dt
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
