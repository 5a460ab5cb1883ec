#include "lammps/fix_rheo_control.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "irregular.h"
#include "kspace.h"
#include "modify.h"
#include "timer.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace control = rheo::control;

namespace {

constexpr double kPi = 3.14159265358979323846;

const char *status_text(int status)
{
  switch (status) {
    case control::kArrested: return "arrested (the shear rate fell below Rarrest)";
    case control::kUnreachable: return "unreachable (the shear rate sat at Rmax for 10 T)";
    case control::kPhiOutOfBounds: return "volume fraction out of bounds";
    default: return "running";
  }
}

// Restart record: a tag and version, then the controller's state.
constexpr double kRestartTag = 16.0e6 + 2;
constexpr int kRestartSize = 11;

bool is_keyword(const char *word)
{
  for (const char *k : {"rate", "stress", "oscillate", "pressure", "steps", "volume_fraction"})
    if (strcmp(word, k) == 0) return true;
  return false;
}

}  // namespace

FixRheoControl::FixRheoControl(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  const std::string usage = "Illegal fix rheo/control command: ";
  if (narg < 7 || strcmp(arg[3], "every") != 0 || strcmp(arg[5], "stress_compute") != 0)
    error->all(FLERR, usage + "expected `fix ID all rheo/control every N stress_compute "
                              "CID rate R | stress S R0 T Rmax Rarrest | oscillate G0 W "
                              "[pressure P T Emax phi_max] [steps n f_1 g_1 ... f_n g_n] "
                              "[volume_fraction PHI]`");
  if (utils::is_integer(arg[4])) control_every_ = utils::inumeric(FLERR, arg[4], false, lmp);
  if (!utils::is_integer(arg[4]) || control_every_ <= 0)
    error->all(FLERR, usage + "every N must be a positive integer, got '{}'", arg[4]);
  compute_id_ = arg[6];

  // A keyword's positive numbers, each named in the error it gives.
  auto positive = [&](int iarg, const char *keyword, const char *name) {
    if (!utils::is_double(arg[iarg]))
      error->all(FLERR, usage + "{} {} must be a number, got '{}'", keyword, name, arg[iarg]);
    const double v = utils::numeric(FLERR, arg[iarg], false, lmp);
    if (!(v > 0) || !std::isfinite(v))
      error->all(FLERR, usage + "{} {} must be positive, got '{}'", keyword, name, arg[iarg]);
    return v;
  };
  // n arguments from arg[first] on.
  auto need = [&](int first, int n, const char *keyword, const char *names) {
    if (first + n > narg) error->all(FLERR, usage + "{} expects {}", keyword, names);
  };

  bool rate_given = false;
  std::vector<std::string> factor_text;    // f_k as given: checked once the mode is known
  auto not_oscillating = [&](const char *keyword) {
    if (oscillate_mode_)
      error->all(FLERR, usage + "oscillate cannot be combined with {} (exactly one of rate, "
                                "stress and oscillate)", keyword);
  };
  for (int iarg = 7; iarg < narg;) {
    if (strcmp(arg[iarg], "rate") == 0) {
      if (rate_given || stress_mode_)
        error->all(FLERR, usage + "rate and stress given twice or both");
      not_oscillating("rate");
      need(iarg + 1, 1, "rate", "R");
      rate_ = positive(iarg + 1, "rate", "R");
      rate_given = true;
      iarg += 2;
    } else if (strcmp(arg[iarg], "stress") == 0) {
      if (rate_given || stress_mode_)
        error->all(FLERR, usage + "rate and stress given twice or both");
      not_oscillating("stress");
      need(iarg + 1, 5, "stress", "S R0 T Rmax Rarrest");
      stress_target_.stress = positive(iarg + 1, "stress", "S");
      rate_ = positive(iarg + 2, "stress", "R0");
      stress_target_.time_constant = positive(iarg + 3, "stress", "T");
      stress_target_.max_rate = positive(iarg + 4, "stress", "Rmax");
      stress_target_.arrest_rate = positive(iarg + 5, "stress", "Rarrest");
      if (stress_target_.arrest_rate >= stress_target_.max_rate)
        error->all(FLERR, usage + "stress Rarrest must be below Rmax");
      if (rate_ > stress_target_.max_rate || rate_ < stress_target_.arrest_rate)
        error->all(FLERR, usage + "stress R0 must lie in [Rarrest, Rmax]");
      stress_mode_ = true;
      iarg += 6;
    } else if (strcmp(arg[iarg], "pressure") == 0) {
      if (pressure_mode_) error->all(FLERR, usage + "pressure given twice");
      need(iarg + 1, 4, "pressure", "P T Emax phi_max");
      pressure_target_.pressure = positive(iarg + 1, "pressure", "P");
      pressure_target_.time_constant = positive(iarg + 2, "pressure", "T");
      pressure_target_.max_strain_rate = positive(iarg + 3, "pressure", "Emax");
      pressure_target_.max_phi = positive(iarg + 4, "pressure", "phi_max");
      if (pressure_target_.max_phi >= 1 || pressure_target_.max_phi <= control::kMinVolumeFraction)
        error->all(FLERR, usage + "pressure phi_max must lie in (0.05, 1), got '{}'",
                   arg[iarg + 4]);
      pressure_mode_ = true;
      iarg += 5;
    } else if (strcmp(arg[iarg], "oscillate") == 0) {
      if (oscillate_mode_) error->all(FLERR, usage + "oscillate given twice");
      if (rate_given || stress_mode_)
        error->all(FLERR, usage + "oscillate cannot be combined with {} (exactly one of rate, "
                                  "stress and oscillate)", rate_given ? "rate" : "stress");
      oscillate_mode_ = true;
      need(iarg + 1, 2, "oscillate", "G0 W");
      amplitude_ = positive(iarg + 1, "oscillate", "G0");
      omega_ = positive(iarg + 2, "oscillate", "W");
      iarg += 3;
    } else if (strcmp(arg[iarg], "steps") == 0) {
      if (!factor_text.empty()) error->all(FLERR, usage + "steps given twice");
      need(iarg + 1, 1, "steps", "n f_1 g_1 ... f_n g_n");
      int n = 0;
      if (utils::is_integer(arg[iarg + 1])) n = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (!utils::is_integer(arg[iarg + 1]) || n <= 0)
        error->all(FLERR, usage + "steps n must be a positive integer, got '{}'", arg[iarg + 1]);
      int given = 0;
      while (iarg + 2 + given < narg && !is_keyword(arg[iarg + 2 + given])) given++;
      if (given != 2 * n)
        error->all(FLERR, usage + "steps n = {} expects 2n = {} numbers f_1 g_1 ... f_n g_n, "
                                  "got {}", n, 2 * n, given);
      for (int k = 0; k < n; k++) {
        const char *f = arg[iarg + 2 + 2 * k];
        if (!utils::is_double(f) || !std::isfinite(utils::numeric(FLERR, f, false, lmp)))
          error->all(FLERR, usage + "steps f_{} must be a number, got '{}'", k + 1, f);
        factor_text.emplace_back(f);
        program_.factor.push_back(utils::numeric(FLERR, f, false, lmp));
        const std::string g = "g_" + std::to_string(k + 1);
        program_.strain.push_back(positive(iarg + 3 + 2 * k, "steps", g.c_str()));
      }
      iarg += 2 + 2 * n;
    } else if (strcmp(arg[iarg], "volume_fraction") == 0) {
      if (volume_mode_) error->all(FLERR, usage + "volume_fraction given twice");
      need(iarg + 1, 1, "volume_fraction", "PHI");
      target_phi_ = positive(iarg + 1, "volume_fraction", "PHI");
      if (target_phi_ <= control::kMinVolumeFraction ||
          target_phi_ > control::kMaxTargetVolumeFraction)
        error->all(FLERR, usage + "volume_fraction PHI must lie in (0.05, 0.74], got '{}'",
                   arg[iarg + 1]);
      volume_mode_ = true;
      iarg += 2;
    } else {
      error->all(FLERR, usage + "unknown keyword '{}'", arg[iarg]);
    }
  }
  if (!rate_given && !stress_mode_ && !oscillate_mode_)
    error->all(FLERR, usage + "one of rate or stress is required, or oscillate");
  // The oscillation's tilt is a closed form at a fixed L_y.
  if (oscillate_mode_ && pressure_mode_)
    error->all(FLERR, usage + "oscillate cannot be combined with pressure");
  if (oscillate_mode_ && !program_.factor.empty())
    error->all(FLERR, usage + "steps needs rate or stress, not oscillate");
  // The isotropic strain is a closed form over one run at one constant rate.
  auto refuse_with_volume = [&](bool given, const char *keyword, const char *why) {
    if (volume_mode_ && given)
      error->all(FLERR, usage + "volume_fraction cannot be combined with {} ({})", keyword, why);
  };
  refuse_with_volume(stress_mode_, "stress", "it needs a constant rate");
  refuse_with_volume(oscillate_mode_, "oscillate", "it needs a constant rate");
  refuse_with_volume(pressure_mode_, "pressure", "both change the box's size");
  refuse_with_volume(!program_.factor.empty(), "steps", "it needs one rate over the run");
  for (size_t k = 0; k < program_.factor.size(); k++) {
    if (stress_mode_ && !(program_.factor[k] > 0))
      error->all(FLERR, usage + "steps f_{} must be positive under stress, got '{}'", k + 1,
                 factor_text[k]);
    if (rate_given && program_.factor[k] == 0)
      error->all(FLERR, usage + "steps f_{} must be nonzero under rate, got '{}'", k + 1,
                 factor_text[k]);
  }
  base_rate_ = rate_;
  base_stress_ = stress_target_.stress;
  if (!program_.factor.empty()) {
    if (stress_mode_) stress_target_.stress = program_.factor[0] * base_stress_;
    else rate_ = program_.factor[0] * base_rate_;
  }

  if (igroup != 0) error->all(FLERR, usage + "the group must be all");
  if (!domain->triclinic) error->all(FLERR, usage + "requires a triclinic box (region prism)");
  if (!domain->xperiodic || !domain->yperiodic)
    error->all(FLERR, usage + "requires periodic x and y");
  if (!atom->radius_flag) error->all(FLERR, usage + "requires atom attribute radius (sphere)");

  // Like fix deform ... remap v: the box changes shape (xy) and, with a pressure target,
  // size (y), with a volume fraction target size (x, y, z); atoms are not remapped
  // (restart_pbc), flips migrate them (pre_exchange).
  box_change |= BOX_CHANGE_XY;
  if (pressure_mode_) box_change |= BOX_CHANGE_Y;
  if (volume_mode_) box_change |= BOX_CHANGE_SIZE;
  no_change_box = 1;
  restart_global = 1;
  restart_pbc = 1;
  pre_exchange_migrate = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  irregular_ = new Irregular(lmp);

  vector_flag = 1;
  size_vector = 7;
  global_freq = 1;
  extvector = 0;
}

FixRheoControl::~FixRheoControl()
{
  delete irregular_;
  // As fix deform: this fix made the box rates non-zero.
  for (int i = 0; i < 6; i++) domain->h_rate[i] = 0.0;
  for (int i = 0; i < 3; i++) domain->h_ratelo[i] = 0.0;
}

Fix *FixRheoControl::creator(LAMMPS *lmp, int narg, char **arg)
{
  return new FixRheoControl(lmp, narg, arg);
}

int FixRheoControl::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixRheoControl::init()
{
  const int icompute = modify->find_compute(compute_id_);
  if (icompute < 0)
    error->all(FLERR, "Illegal fix rheo/control command: stress_compute {} does not exist",
               compute_id_);
  pressure_compute_ = modify->compute[icompute];
  if (!pressure_compute_->pressflag || !pressure_compute_->vector_flag ||
      pressure_compute_->size_vector < 6)
    error->all(FLERR, "Illegal fix rheo/control command: stress_compute {} is not a pressure "
                      "compute", compute_id_);
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] != this && (utils::strmatch(modify->fix[i]->style, "^deform") ||
                                   strcmp(modify->fix[i]->style, "rheo/control") == 0))
      error->all(FLERR, "Fix rheo/control cannot be used with fix {} (both move the box)",
                 modify->fix[i]->style);

  // Domain::init sets these for fix deform only (by style name); ghost and remapped
  // velocities then carry h_rate. AtomVec keeps a copy taken in Atom::init, before this.
  domain->deform_flag = 1;
  domain->deform_vremap = 1;
  domain->deform_groupbit = groupbit;
  atom->avec->init();

  for (int i = 0; i < 6; i++) domain->h_rate[i] = 0.0;
  for (int i = 0; i < 3; i++) domain->h_ratelo[i] = 0.0;
  // t0 and the tilt at t0, at the first run's start: no step passes between the fix's
  // definition and it, and only here is LAMMPS's clock right after a read_restart
  // (Integrate::init resets atimestep to the restart's step, atime to 0). A restarted fix
  // continues the time since t0 it stored.
  if (!anchored_) {
    t0_ = simulation_time(update->beginstep) - time_at_anchor_;
    if (!restored_) tilt_t0_ = domain->xy;
    anchored_ = true;
  }
  if (volume_mode_) {
    // phi0 at this run's start (setup sums the particle volume only after init); eps = 0
    // once phi is at PHI: the box then keeps its size and shears as `rate R` does.
    sum_particle_volume();
    eps_yy_ = control::volume_strain_rate(volume_fraction(), target_phi_,
                                          (update->endstep - update->beginstep) * update->dt);
  }
  if (oscillate_mode_) {
    // The rate at the run's start (fix deform's wiggle leaves h_rate 0 until its first
    // end_of_step).
    const double phase = omega_ * time_since_t0(update->beginstep);
    rate_ = amplitude_ * omega_ * cos(phase);
    domain->h_rate[5] = omega_ * (amplitude_ * domain->yprd) * cos(phase);
    return;
  }
  // A constant rate moves the box as fix deform does, from the run's start to its end;
  // a controlled one from one update to the next.
  last_control_step_ = update->beginstep;
  start_segment(update->beginstep,
                controls() ? next_control_step(update->beginstep) : update->endstep);
}

void FixRheoControl::sum_particle_volume()
{
  double local = 0;
  for (int i = 0; i < atom->nlocal; i++)
    local += 4.0 / 3.0 * kPi * atom->radius[i] * atom->radius[i] * atom->radius[i];
  MPI_Allreduce(&local, &particle_volume_, 1, MPI_DOUBLE, MPI_SUM, world);
}

void FixRheoControl::setup(int /*vflag*/)
{
  sum_particle_volume();
  // The stress is tallied on the control steps only (as fix press/berendsen asks).
  if (controls()) pressure_compute_->addstep(next_control_step(update->ntimestep));
}

bigint FixRheoControl::next_control_step(bigint step) const
{
  return (step / control_every_ + 1) * control_every_;
}

// LAMMPS's simulation time (thermo's `time`) at a step of the current run.
double FixRheoControl::simulation_time(bigint step) const
{
  return update->atime + (step - update->atimestep) * update->dt;
}

double FixRheoControl::time_since_t0(bigint step) const
{
  return anchored_ ? simulation_time(step) - t0_ : time_at_anchor_;
}

double FixRheoControl::volume_fraction() const
{
  return particle_volume_ / (domain->xprd * domain->yprd * domain->zprd);
}

// The box rates and the closed form from here: fix deform's ERATE (eps = 0) or, with L_y
// moving at eps, d(xy)/dt = rate L_y with L_y = L_y0 exp(eps tau) (fix deform's TRATE),
// or, with every extent moving at eps, d(xy)/dt = eps xy + rate L_y.
void FixRheoControl::start_segment(bigint step, bigint horizon)
{
  segment_.start_step = step;
  segment_.horizon_step = horizon;
  segment_.tilt = domain->xy;
  for (int k = 0; k < 3; k++) {
    segment_.lo[k] = domain->boxlo[k];
    segment_.hi[k] = domain->boxhi[k];
  }
  const double ly = segment_.hi[1] - segment_.lo[1];
  const double delt = (horizon - step) * update->dt;
  // fix deform: tilt_stop = tilt_start + delt*rate*L_y, h_rate = (stop - start) / delt.
  segment_.tilt_stop = segment_.tilt + delt * rate_ * ly;
  if (eps_yy_ == 0.0 && delt != 0.0)
    domain->h_rate[5] = (segment_.tilt_stop - segment_.tilt) / delt;
  else
    domain->h_rate[5] = rate_ * ly;
  // The extents move by an affine remap of the positions (move_box), not as a flow:
  // h_rate[0..2] and h_ratelo stay 0 (docs/control.md, "Why the dilation is no flow").
  domain->h_rate[1] = 0.0;
  domain->h_ratelo[1] = 0.0;
}

// The segment's tilt and box bounds at this step (fix deform's ERATE, or TRATE in y, or
// TRATE in x, y and z with the tilt scaled along).
double FixRheoControl::segment_tilt(bigint step, double *lo, double *hi) const
{
  const Segment &s = segment_;
  const double tau = (step - s.start_step) * update->dt;
  for (int k = 0; k < 3; k++) {
    lo[k] = domain->boxlo[k];
    hi[k] = domain->boxhi[k];
  }
  if (dilates())
    for (int k = first_dilated(); k <= last_dilated(); k++) {
      lo[k] = 0.5 * (s.lo[k] + s.hi[k]) - 0.5 * ((s.hi[k] - s.lo[k]) * exp(eps_yy_ * tau));
      hi[k] = 0.5 * (s.lo[k] + s.hi[k]) + 0.5 * ((s.hi[k] - s.lo[k]) * exp(eps_yy_ * tau));
    }
  if (eps_yy_ == 0.0) {
    double delta = step - s.start_step;
    if (delta != 0.0) delta /= s.horizon_step - s.start_step;
    return s.tilt + delta * (s.tilt_stop - s.tilt);
  }
  if (volume_mode_) return control::dilated_tilt(s.tilt, s.hi[1] - s.lo[1], rate_, eps_yy_, tau);
  return s.tilt + rate_ * (s.hi[1] - s.lo[1]) * tau * control::expm1_ratio(eps_yy_ * tau);
}

void FixRheoControl::move_box(bigint step)
{
  double lo[3], hi[3];
  const double tilt = segment_tilt(step, lo, hi);
  set_tilt(tilt, lo, hi);
  if (dilates()) domain->h_rate[5] = rate_ * domain->yprd;
}

// The oscillation in closed form from t0, as fix deform's wiggle from its run's start:
// tilt = tilt(t0) + G0 L_y sin(W tau), h_rate = W G0 L_y cos(W tau), flips as for the rate.
void FixRheoControl::oscillate_box(bigint step)
{
  const double phase = omega_ * time_since_t0(step);
  const double tilt_amplitude = amplitude_ * domain->yprd;
  set_tilt(tilt_t0_ + tilt_amplitude * sin(phase), domain->boxlo, domain->boxhi);
  domain->h_rate[5] = omega_ * tilt_amplitude * cos(phase);
  rate_ = amplitude_ * omega_ * cos(phase);
  const double strain = amplitude_ * sin(phase);
  // |the strain's change| is |rate| dt but for the step in which the rate changes sign.
  path_strain_ += fabs(strain - strain_);
  strain_ = strain;
}

// fix deform's end_of_step for xy (and trate), in its order of operations, from the
// tilt and box bounds for this step.
void FixRheoControl::set_tilt(double tilt, const double *lo, const double *hi)
{
  // Closest to the current tilt modulo the box length (it may have flipped since): this
  // step's L_x, the period of the tilt in the box it goes with.
  const double *h = domain->h;
  const double denom = hi[0] - lo[0];
  const double current = h[5] / h[0];
  while (tilt / denom - current > 0.0) tilt -= denom;
  while (tilt / denom - current < 0.0) tilt += denom;
  if (fabs(tilt / denom - 1.0 - current) < fabs(tilt / denom - current)) tilt -= denom;

  // Flip (`flip yes`): on the next step, before reneighbouring, in pre_exchange().
  const double xprdinv = 1.0 / denom;
  if (tilt * xprdinv < -0.5 || tilt * xprdinv > 0.5) {
    tilt_flip_ = tilt;
    flipxy_ = 0;
    if (tilt_flip_ * xprdinv < -0.5) {
      tilt_flip_ += denom;
      flipxy_ = 1;
    }
    if (tilt_flip_ * xprdinv > 0.5) {
      tilt_flip_ -= denom;
      flipxy_ = -1;
    }
    flip_ = flipxy_ != 0;
    if (flip_) next_reneighbor = update->ntimestep + 1;
  }

  if (dilates()) {
    // As fix deform's `remap x`, for y alone or for x, y and z: each position keeps its
    // fraction of each moving extent (so its fractional coordinates in the box scaled
    // with it), the velocities stay.
    double **x = atom->x;
    const int *mask = atom->mask;
    for (int k = first_dilated(); k <= last_dilated(); k++) {
      const double old_lo = domain->boxlo[k];
      const double scale = (hi[k] - lo[k]) / (domain->boxhi[k] - old_lo);
      for (int i = 0; i < atom->nlocal; i++)
        if (mask[i] & groupbit) x[i][k] = lo[k] + (x[i][k] - old_lo) * scale;
      domain->boxlo[k] = lo[k];
      domain->boxhi[k] = hi[k];
    }
  }
  domain->xy = tilt;
  domain->set_global_box();
  domain->set_local_box();
  if (force->kspace) force->kspace->setup();
}

void FixRheoControl::pre_exchange()
{
  if (flip_ == 0) return;
  domain->xy = tilt_flip_;
  domain->set_global_box();
  domain->set_local_box();
  domain->image_flip(flipxy_, 0, 0);
  double **x = atom->x;
  imageint *image = atom->image;
  for (int i = 0; i < atom->nlocal; i++) domain->remap(x[i], image[i]);
  domain->x2lamda(atom->nlocal);
  irregular_->migrate_atoms();
  domain->lamda2x(atom->nlocal);
  flip_ = 0;
}

void FixRheoControl::end_of_step()
{
  const bigint step = update->ntimestep;
  if (oscillate_mode_) {
    oscillate_box(step);
  } else {
    move_box(step);
    strain_ += rate_ * update->dt;
    const double path = fabs(rate_) * update->dt;
    path_strain_ += path;
    // Before the controller's update: an update at the switch step has the new target.
    if (!program_.factor.empty() && control::advance(program_, position_, path))
      next_program_segment(step);
  }
  if (controls() && step % control_every_ == 0 && status_ == control::kRunning) control(step);
  if (status_ != control::kRunning) {
    if (!status_logged_ && comm->me == 0)
      utils::logmesg(lmp, "fix rheo/control: status {} {} at step {}, the run ends\n", status_,
                     status_text(status_), step);
    status_logged_ = true;
    timer->force_timeout();
  }
}

// The step program's next segment, from this step: its rate (a new box segment, as at a
// run's start), or its stress target (the controller's rate carries on).
void FixRheoControl::next_program_segment(bigint step)
{
  const double factor = program_.factor[position_.segment];
  if (stress_mode_) {
    stress_target_.stress = factor * base_stress_;
    return;
  }
  rate_ = factor * base_rate_;
  start_segment(step, controls() ? next_control_step(step) : update->endstep);
}

// One controller update from the stress tallied at this step, then a new segment.
void FixRheoControl::control(bigint step)
{
  pressure_compute_->compute_vector();
  const double *p = pressure_compute_->vector;    // xx, yy, zz, xy, xz, yz
  const double dt_c = (step - last_control_step_) * update->dt;
  last_control_step_ = step;
  if (stress_mode_ && dt_c > 0) {
    control::StressState state{rate_, time_at_cap_, static_cast<control::Status>(status_)};
    state = control::update_stress(stress_target_, state, -p[3], dt_c);
    rate_ = state.rate;
    time_at_cap_ = state.time_at_cap;
    status_ = state.status;
  }
  if (pressure_mode_) {
    eps_yy_ = control::pressure_strain_rate(pressure_target_, p[1]);
    const double dt_next = control_every_ * update->dt;
    if (control::refuses_strain(pressure_target_, volume_fraction(), eps_yy_, dt_next)) {
      eps_yy_ = 0.0;
      if (status_ == control::kRunning) status_ = control::kPhiOutOfBounds;
    }
  }
  start_segment(step, step + control_every_);
  pressure_compute_->addstep(step + control_every_);
}

double FixRheoControl::compute_vector(int n)
{
  switch (n) {
    case 0: return rate_;
    case 1: return eps_yy_;
    case 2: return volume_fraction();
    case 3: return status_;
    case 4: return strain_;
    case 5: return program_.factor.empty() ? 0.0 : position_.segment;
    case 6: return path_strain_;
    default: return 0.0;
  }
}

void FixRheoControl::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  // The time since t0, not t0: this LAMMPS's restart files do not keep update->atime, so
  // its clock restarts at 0 in the run after read_restart.
  const double state[kRestartSize] = {kRestartTag,
                                      rate_,
                                      eps_yy_,
                                      strain_,
                                      time_at_cap_,
                                      static_cast<double>(status_),
                                      time_since_t0(update->ntimestep),
                                      tilt_t0_,
                                      static_cast<double>(position_.segment),
                                      position_.path,
                                      path_strain_};
  const int size = kRestartSize * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(double), kRestartSize, fp);
}

// The fix line given after read_restart sets the targets; the state continues. A rate
// fixed by the line (`rate R`) stays the line's, times the step program's factor of the
// stored segment.
void FixRheoControl::restart(char *buf)
{
  // The tag first: an older record is shorter than this one.
  double tag;
  memcpy(&tag, buf, sizeof(tag));
  if (tag != kRestartTag)
    error->all(FLERR, "Fix rheo/control: the restart file's state is not this version's");
  double state[kRestartSize];
  memcpy(state, buf, sizeof(state));
  if (stress_mode_) rate_ = state[1];
  if (pressure_mode_) eps_yy_ = state[2];
  strain_ = state[3];
  time_at_cap_ = stress_mode_ ? state[4] : 0.0;
  status_ = static_cast<int>(state[5]);
  time_at_anchor_ = state[6];
  tilt_t0_ = state[7];
  anchored_ = false;
  restored_ = true;
  path_strain_ = state[10];
  if (!program_.factor.empty()) {
    const int last = static_cast<int>(program_.factor.size()) - 1;
    position_.segment = std::min(static_cast<int>(state[8]), last);
    position_.path = state[9];
    const double factor = program_.factor[position_.segment];
    if (stress_mode_) stress_target_.stress = factor * base_stress_;
    else rate_ = factor * base_rate_;
  }
}
