#include "lammps/pair_cohesion.h"

#include <cmath>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

using namespace LAMMPS_NS;

namespace {
const char *const kCoeffNames[] = {"F_a", "h_a"};
}    // namespace

PairCohesion::PairCohesion(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  // tallied per pair, as granular (which sets this too, so a hybrid with it tallies anyway)
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  // `compute ID all pair cohesion`: cohesive bonds
  nextra = 1;
  pvector = new double[nextra];
  pvector[0] = 0.0;
}

PairCohesion::~PairCohesion()
{
  delete[] pvector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(coeffs);
    delete[] maxrad;
  }
}

void PairCohesion::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(coeffs, n + 1, n + 1, static_cast<int>(NCOEFF), "pair:coeffs");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  maxrad = new double[n + 1];
  for (int i = 0; i <= n; i++) maxrad[i] = 0.0;
}

void PairCohesion::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (eflag_global) pvector[0] = 0.0;

  double **x = atom->x;
  double **f = atom->f;
  int *type = atom->type;
  double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double two_over_a = 2.0 / a_ref;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xtmp = x[i][0];
    const double ytmp = x[i][1];
    const double ztmp = x[i][2];
    const double radi = radius[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double *c = coeffs[itype][type[j]];
      const double radj = radius[j];
      const double radsum = radi + radj;
      const double reach = radsum + c[H_A];
      if (!(rsq < reach * reach)) continue;

      // F_a times the reduced radius over that of two spheres of radius a
      const double r = sqrt(rsq);
      const double fmag = c[F_A] * (radi * radj / radsum) * two_over_a;
      const double fpair = -fmag / r;    // LAMMPS's fpair: force on i is fpair * del

      f[i][0] += delx * fpair;
      f[i][1] += dely * fpair;
      f[i][2] += delz * fpair;
      if (newton_pair || j < nlocal) {
        f[j][0] -= delx * fpair;
        f[j][1] -= dely * fpair;
        f[j][2] -= delz * fpair;
      }

      double evdwl = 0.0;
      if (eflag) evdwl = fmag * (r - radsum - c[H_A]);    // -F_a (h_a - h): zero at h_a
      if (eflag_global) pvector[0] += (newton_pair || j < nlocal) ? 1.0 : 0.5;
      if (evflag) ev_tally(i, j, nlocal, newton_pair, evdwl, 0.0, fpair, delx, dely, delz);
    }
  }
}

/* ----------------------------------------------------------------------
   pair_style cohesion a
------------------------------------------------------------------------- */

void PairCohesion::settings(int narg, char **arg)
{
  if (narg != 1)
    error->all(FLERR, "Illegal pair_style cohesion command: pair_style cohesion a needs 1 "
                      "number (the reference radius), got {}", narg);
  a_ref = utils::numeric(FLERR, arg[0], false, lmp);
  if (!std::isfinite(a_ref) || !(a_ref > 0))
    error->all(FLERR, "Illegal pair_style cohesion a = {}: must be > 0", arg[0]);
}

/* ----------------------------------------------------------------------
   pair_coeff I J F_a h_a
------------------------------------------------------------------------- */

void PairCohesion::coeff(int narg, char **arg)
{
  if (narg != 2 + NCOEFF)
    error->all(FLERR, "Incorrect args for pair coefficients: pair_coeff I J F_a h_a for "
                      "cohesion needs 2 numbers, got {}", narg - 2);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  double one[NCOEFF];
  for (int k = 0; k < NCOEFF; k++) {
    one[k] = utils::numeric(FLERR, arg[2 + k], false, lmp);
    // F_a >= 0 (0: off); h_a > 0, a range of zero would make the force act on overlapping
    // pairs only. std::isfinite also refuses inf and nan.
    const bool range = k == H_A;
    if (!std::isfinite(one[k]) || (range ? !(one[k] > 0) : !(one[k] >= 0)))
      error->all(FLERR, "Illegal pair_coeff cohesion {} = {}: must be {}", kCoeffNames[k],
                 arg[2 + k], range ? "> 0" : ">= 0");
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

void PairCohesion::init_style()
{
  if (!atom->radius_flag) error->all(FLERR, "Pair cohesion requires atom attribute radius");
  neighbor->request(this, instance_me);    // a plain half list, cutoffs from init_one

  // largest radius per type over all atoms, for the cutoffs (init_one)
  const int n = atom->ntypes;
  double *onerad = new double[n + 1];
  for (int t = 0; t <= n; t++) onerad[t] = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    onerad[atom->type[i]] = MAX(onerad[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], n, MPI_DOUBLE, MPI_MAX, world);
  delete[] onerad;
}

double PairCohesion::init_one(int i, int j)
{
  if (setflag[i][j] == 0)    // mixed geometrically, as pair granular does
    for (int k = 0; k < NCOEFF; k++)
      coeffs[i][j][k] = coeffs[j][i][k] = sqrt(coeffs[i][i][k] * coeffs[j][j][k]);

  // the largest radii of the two types plus the range; a type with no atoms yet gets the
  // largest of all, so as not to shrink the bins (as granular)
  if (maxrad[i] > 0.0 && maxrad[j] > 0.0) return maxrad[i] + maxrad[j] + coeffs[i][j][H_A];
  double cutmax = 0.0;
  for (int s = 1; s <= atom->ntypes; s++)
    for (int t = s; t <= atom->ntypes; t++)
      if (setflag[s][t]) cutmax = MAX(cutmax, maxrad[s] + maxrad[t] + coeffs[s][t][H_A]);
  return cutmax;
}

void PairCohesion::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(coeffs[i][j], sizeof(double), NCOEFF, fp);
    }
}

void PairCohesion::read_restart(FILE *fp)
{
  read_restart_settings(fp);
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

void PairCohesion::write_restart_settings(FILE *fp)
{
  fwrite(&a_ref, sizeof(double), 1, fp);
}

void PairCohesion::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &a_ref, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&a_ref, 1, MPI_DOUBLE, 0, world);
}

// For `neighbor multi` (cutoffs from sizes): contact plus the largest range of any pair.
double PairCohesion::largest_range() const
{
  double out = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) out = MAX(out, coeffs[i][j][H_A]);
  return out;
}

double PairCohesion::atom2cut(int i)
{
  return 2.0 * atom->radius[i] + largest_range();
}

double PairCohesion::radii2cut(double r1, double r2)
{
  return r1 + r2 + largest_range();
}
