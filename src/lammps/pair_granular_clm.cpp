#include "lammps/pair_granular_clm.h"

#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;

namespace {
// pair granular's threshold for rotating the spring back into the contact plane.
constexpr double kFrameEpsilon = 1e-10;
const std::string kDummyId = std::string(PairGranularCLM::history_fix_id) + "_DUMMY";
const char *const kCoeffNames[] = {"kn", "damp_n", "kt", "damp_t", "mu", "F_CL"};
}    // namespace

PairGranularCLM::PairGranularCLM(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;    // forces are not central: tallied per pair
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  beyond_contact = 0;
  nondefault_history_transfer = 0;    // xi_ji = -xi_ij, fix NEIGH_HISTORY's default
  // `compute ID all pair granular/clm`: frictional, touching and sliding contacts.
  nextra = 3;
  pvector = new double[nextra];
  for (int k = 0; k < nextra; k++) pvector[k] = 0.0;
  dt = update->dt;

  // One instance only (the fix ID is fixed: see the header).
  if (modify->find_fix(kDummyId) >= 0 || modify->find_fix(history_fix_id) >= 0)
    error->all(FLERR, "pair_style granular/clm can be used once per simulation only");
  // Placeholder for the fix NEIGH_HISTORY created in init_style, so that it keeps this
  // place in the list of fixes (as pair granular does).
  fix_dummy = dynamic_cast<FixDummy *>(modify->add_fix(kDummyId + " all DUMMY"));
}

PairGranularCLM::~PairGranularCLM()
{
  delete[] pvector;
  if (!fix_history)
    modify->delete_fix(kDummyId);
  else
    modify->delete_fix(history_fix_id);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(coeffs);
    delete[] maxrad;
  }
}

void PairGranularCLM::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(coeffs, n + 1, n + 1, static_cast<int>(NCOEFF), "pair:coeffs");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  maxrad = new double[n + 1];
}

/* ----------------------------------------------------------------------
   the same loop as PairGranular::compute for hooke / viscoelastic damping /
   linear_history, statement for statement (same rounding), plus the critical load rule
------------------------------------------------------------------------- */

void PairGranularCLM::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (eflag_global)
    for (int k = 0; k < nextra; k++) pvector[k] = 0.0;
  const bool historyupdate = !update->setupflag;

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  int *type = atom->type;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xtmp = x[i][0];
    const double ytmp = x[i][1];
    const double ztmp = x[i][2];
    const double radi = radius[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const int jtype = type[j];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radj = radius[j];
      const double radsum = radi + radj;
      double *history = &allhistory[size_history * jj];

      if (!(rsq < radsum * radsum)) {    // apart: no spring
        touch[jj] = 0;
        history[0] = history[1] = history[2] = 0.0;
        continue;
      }
      touch[jj] = 1;
      const double *c = coeffs[itype][jtype];
      const double Reff = radi * radj / radsum;
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double nx = delx * rinv;
      const double ny = dely * rinv;
      const double nz = delz * rinv;

      // relative translational velocity and its normal component
      const double vr1 = v[i][0] - v[j][0];
      const double vr2 = v[i][1] - v[j][1];
      const double vr3 = v[i][2] - v[j][2];
      const double vnnr = vr1 * nx + vr2 * ny + vr3 * nz;
      const double vn1 = nx * vnnr;
      const double vn2 = ny * vnnr;
      const double vn3 = nz * vnnr;

      double meff = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
      if (mask[i] & freeze_group_bit) meff = rmass[j];
      if (mask[j] & freeze_group_bit) meff = rmass[i];

      // hooke normal force, viscoelastic damping (pair granular's default)
      const double delta = radsum - r;
      const double dR = delta * Reff;
      const double Fne = c[KN] * delta;    // the spring part, F_n of the critical load rule
      const double a = sqrt(dR);
      const double damp_normal = a * meff;
      const double damp_normal_prefactor = c[DAMP_N] * damp_normal;
      const double Fdamp = -damp_normal_prefactor * vnnr;
      const double Fntot = Fne + Fdamp;

      // relative tangential velocity at the contact
      const double vt1 = vr1 - vn1;
      const double vt2 = vr2 - vn2;
      const double vt3 = vr3 - vn3;
      const double wr1 = (radi * omega[i][0] + radj * omega[j][0]);
      const double wr2 = (radi * omega[i][1] + radj * omega[j][1]);
      const double wr3 = (radi * omega[i][2] + radj * omega[j][2]);
      const double vtr1 = vt1 - (nz * wr2 - ny * wr3);
      const double vtr2 = vt2 - (nx * wr3 - nz * wr1);
      const double vtr3 = vt3 - (ny * wr1 - nx * wr2);

      const bool frictional = Fne >= c[F_CL];
      const double weight = (newton_pair || j < nlocal) ? 1.0 : 0.5;    // seen from both sides
      if (eflag_global) {
        pvector[1] += weight;
        if (frictional) pvector[0] += weight;
      }

      double fs1 = 0.0, fs2 = 0.0, fs3 = 0.0;
      if (!frictional) {
        // below the critical load: frictionless, the spring starts again from zero
        history[0] = history[1] = history[2] = 0.0;
      } else {
        // Coulomb cap mu (|F| - F_CL): with F_CL = 0 granular's mu |F| exactly
        const double Fncrit = fabs(Fntot) - c[F_CL];
        const double Fscrit = c[MU] * (Fncrit > 0.0 ? Fncrit : 0.0);
        const double k_tangential = c[KT];
        const double damp_tangential = c[DAMP_T] * damp_normal_prefactor;

        // rotate the spring into the contact plane, keeping its length (Luding 2008,
        // eq. 17), then stretch it by the tangential surface displacement of this step
        if (historyupdate) {
          const double rsht = history[0] * nx + history[1] * ny + history[2] * nz;
          if (fabs(rsht) * k_tangential > kFrameEpsilon * Fscrit) {
            const double shrmag = sqrt(history[0] * history[0] + history[1] * history[1] +
                                       history[2] * history[2]);
            history[0] -= rsht * nx;
            history[1] -= rsht * ny;
            history[2] -= rsht * nz;
            const double prjmag = sqrt(history[0] * history[0] + history[1] * history[1] +
                                       history[2] * history[2]);
            const double scalefac = prjmag > 0 ? shrmag / prjmag : 0;
            history[0] *= scalefac;
            history[1] *= scalefac;
            history[2] *= scalefac;
          }
          history[0] += vtr1 * dt;
          history[1] += vtr2 * dt;
          history[2] += vtr3 * dt;
        }

        fs1 = -k_tangential * history[0] - damp_tangential * vtr1;
        fs2 = -k_tangential * history[1] - damp_tangential * vtr2;
        fs3 = -k_tangential * history[2] - damp_tangential * vtr3;

        // sliding: the force is put back on the cap and the spring shortened to match
        const double fs = sqrt(fs1 * fs1 + fs2 * fs2 + fs3 * fs3);
        if (fs > Fscrit) {
          if (eflag_global) pvector[2] += weight;
          const double shrmag = sqrt(history[0] * history[0] + history[1] * history[1] +
                                     history[2] * history[2]);
          if (shrmag != 0.0) {
            history[0] = -1.0 / k_tangential * (Fscrit * fs1 / fs + damp_tangential * vtr1);
            history[1] = -1.0 / k_tangential * (Fscrit * fs2 / fs + damp_tangential * vtr2);
            history[2] = -1.0 / k_tangential * (Fscrit * fs3 / fs + damp_tangential * vtr3);
            fs1 *= Fscrit / fs;
            fs2 *= Fscrit / fs;
            fs3 *= Fscrit / fs;
          } else {
            fs1 = fs2 = fs3 = 0.0;
          }
        }
      }

      // apply forces and torques
      const double fx = nx * Fntot + fs1;
      const double fy = ny * Fntot + fs2;
      const double fz = nz * Fntot + fs3;
      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;

      const double tor1 = ny * fs3 - nz * fs2;
      const double tor2 = nz * fs1 - nx * fs3;
      const double tor3 = nx * fs2 - ny * fs1;
      double dist_to_contact = radi - 0.5 * delta;
      torque[i][0] -= dist_to_contact * tor1;
      torque[i][1] -= dist_to_contact * tor2;
      torque[i][2] -= dist_to_contact * tor3;

      if (newton_pair || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
        dist_to_contact = radj - 0.5 * delta;
        torque[j][0] -= dist_to_contact * tor1;
        torque[j][1] -= dist_to_contact * tor2;
        torque[j][2] -= dist_to_contact * tor3;
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fx, fy, fz, delx, dely, delz);
    }
  }
}

void PairGranularCLM::settings(int narg, char ** /* arg */)
{
  if (narg != 0)
    error->all(FLERR, "Illegal pair_style granular/clm command: it takes no arguments "
                      "(the coefficients go in pair_coeff)");
}

/* ----------------------------------------------------------------------
   pair_coeff I J kn damp_n kt damp_t mu F_CL
------------------------------------------------------------------------- */

void PairGranularCLM::coeff(int narg, char **arg)
{
  if (narg != 2 + NCOEFF)
    error->all(FLERR, "Incorrect args for pair coefficients: pair_coeff I J kn damp_n kt "
                      "damp_t mu F_CL for granular/clm needs 6 numbers, got {}", narg - 2);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  double one[NCOEFF];
  for (int k = 0; k < NCOEFF; k++) {
    one[k] = utils::numeric(FLERR, arg[2 + k], false, lmp);
    // kn, kt > 0: the spring is divided by kt when sliding; the rest >= 0 (std::isfinite
    // also refuses inf and nan)
    const bool stiffness = k == KN || k == KT;
    if (!std::isfinite(one[k]) || (stiffness ? !(one[k] > 0) : !(one[k] >= 0)))
      error->all(FLERR, "Illegal pair_coeff granular/clm {} = {}: must be {}", kCoeffNames[k],
                 arg[2 + k], stiffness ? "> 0" : ">= 0");
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      for (int k = 0; k < NCOEFF; k++) coeffs[i][j][k] = coeffs[j][i][k] = one[k];
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairGranularCLM::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Pair granular/clm requires atom attributes radius, rmass");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair granular/clm requires ghost atoms store velocity");
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i]->rigid_flag)
      error->all(FLERR, "Pair granular/clm does not support fix rigid (fix {})",
                 modify->fix[i]->id);

  // a size list with history: fix NEIGH_HISTORY keeps one spring per listed pair
  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;
  dt = update->dt;

  // On the first init the fix replaces the placeholder, taking its place among the
  // fixes; with a restart file it picks up the springs written there (same ID).
  if (fix_history == nullptr) {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(
        kDummyId, std::string(history_fix_id) + " all NEIGH_HISTORY " +
                      std::to_string(size_history), 1));
    fix_history->pair = this;
    fix_dummy = nullptr;
  }

  const int ifreeze = modify->find_fix_by_style("^freeze");
  freeze_group_bit = ifreeze < 0 ? 0 : modify->fix[ifreeze]->groupbit;

  // largest radius per type over all atoms, for the cutoffs (init_one)
  const int n = atom->ntypes;
  double *onerad = new double[n + 1];
  for (int t = 0; t <= n; t++) onerad[t] = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    onerad[atom->type[i]] = MAX(onerad[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], n, MPI_DOUBLE, MPI_MAX, world);
  delete[] onerad;
}

double PairGranularCLM::init_one(int i, int j)
{
  if (setflag[i][j] == 0)    // mixed geometrically, as pair granular does
    for (int k = 0; k < NCOEFF; k++)
      coeffs[i][j][k] = coeffs[j][i][k] = sqrt(coeffs[i][i][k] * coeffs[j][j][k]);

  // contact range: the largest radii of the two types (granular's cutoff); a type with
  // no atoms yet gets the largest contact range of all, so as not to shrink the bins
  if (maxrad[i] > 0.0 && maxrad[j] > 0.0) return maxrad[i] + maxrad[j];
  double cutmax = 0.0;
  for (int t = 1; t <= atom->ntypes; t++) cutmax = MAX(cutmax, 2.0 * maxrad[t]);
  return cutmax;
}

void PairGranularCLM::write_restart(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(coeffs[i][j], sizeof(double), NCOEFF, fp);
    }
}

void PairGranularCLM::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0)
          utils::sfread(FLERR, coeffs[i][j], sizeof(double), NCOEFF, fp, nullptr, error);
        MPI_Bcast(coeffs[i][j], NCOEFF, MPI_DOUBLE, 0, world);
        for (int k = 0; k < NCOEFF; k++) coeffs[j][i][k] = coeffs[i][j][k];
      }
    }
}

void PairGranularCLM::reset_dt()
{
  dt = update->dt;
}

double PairGranularCLM::atom2cut(int i)
{
  return 2.0 * atom->radius[i];
}

double PairGranularCLM::radii2cut(double r1, double r2)
{
  return r1 + r2;
}
