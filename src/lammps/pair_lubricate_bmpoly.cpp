#include "lammps/pair_lubricate_bmpoly.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lammps/imposed_flow.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

using namespace LAMMPS_NS;
using rheo::lubrication::larger;
using rheo::lubrication::Vec3;

namespace {
// One row of a LAMMPS per-atom (n x 3) array (see rows in the header).
struct Triple {
  double x, y, z;
};
static_assert(sizeof(Triple) == 3 * sizeof(double), "Triple must alias a double[3] row");
}  // namespace

PairLubricateBmpoly::PairLubricateBmpoly(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  restartinfo = 0;    // in.run always restates the pair style
  no_virial_fdotr_compute = 1;    // lubrication forces are not central: tally explicitly
  // `compute ID all pair lubricate/bmpoly` reads, on energy steps, [1] the sum of contact
  // overlaps and [2] the number of touching pairs (summed over ranks by compute pair):
  // the mean overlap and contact number of the rate-independent checks (docs/physics.md).
  nextra = 2;
  pvector = new double[nextra];
  pvector[0] = pvector[1] = 0.0;
}

PairLubricateBmpoly::~PairLubricateBmpoly()
{
  delete[] pvector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairLubricateBmpoly::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
}

/* ----------------------------------------------------------------------
   mu flaglog flagfld h_min h_cut flagHI flagVF
------------------------------------------------------------------------- */

void PairLubricateBmpoly::settings(int narg, char **arg)
{
  if (narg != 7)
    error->all(FLERR,
               "Illegal pair_style lubricate/bmpoly command: expected 7 arguments "
               "(mu flaglog flagfld h_min h_cut flagHI flagVF), got {}",
               narg);

  auto flag = [&](int i, const char *name) {
    const int value = utils::inumeric(FLERR, arg[i], false, lmp);
    if (value != 0 && value != 1)
      error->all(FLERR, "Illegal pair_style lubricate/bmpoly {} = {}: must be 0 or 1", name,
                 arg[i]);
    return value == 1;
  };
  lub_.viscosity = utils::numeric(FLERR, arg[0], false, lmp);
  lub_.log_terms = flag(1, "flaglog");
  drag_on_ = flag(2, "flagfld");
  lub_.h_min = utils::numeric(FLERR, arg[3], false, lmp);
  lub_.h_cut = utils::numeric(FLERR, arg[4], false, lmp);
  pair_terms_on_ = flag(5, "flagHI");
  const bool volume_fraction_correction = flag(6, "flagVF");

  if (!(lub_.viscosity > 0))
    error->all(FLERR, "Illegal pair_style lubricate/bmpoly mu = {}: must be > 0", arg[0]);
  if (!(lub_.h_min > 0))
    error->all(FLERR, "Illegal pair_style lubricate/bmpoly h_min = {}: must be > 0", arg[3]);
  if (!(lub_.h_cut > lub_.h_min))
    error->all(FLERR, "Illegal pair_style lubricate/bmpoly h_cut = {}: must exceed h_min = {}",
               arg[4], arg[3]);
  // The FLD volume-fraction correction rescales the drag (to ~0.5x Stokes at phi = 0.55):
  // that is not the seed's model, so it is refused rather than half-implemented.
  if (volume_fraction_correction)
    error->all(FLERR, "pair_style lubricate/bmpoly flagVF = 1 is not supported: the "
                      "volume-fraction correction is not part of this model; use flagVF = 0");
}

void PairLubricateBmpoly::coeff(int narg, char **arg)
{
  if (narg != 2)
    error->all(FLERR, "Incorrect args for pair coefficients: pair_coeff I J for "
                      "lubricate/bmpoly takes no parameters");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairLubricateBmpoly::init_style()
{
  if (!atom->sphere_flag)
    error->all(FLERR, "Pair lubricate/bmpoly requires atom style sphere");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair lubricate/bmpoly requires ghost atoms store velocity: "
                      "use comm_modify vel yes");

  // Largest radius of each type over all ranks: cutoffs then cover every pair whose
  // surface gap is below h_cut, whatever other styles ask for.
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  max_radius_.assign(ntypes + 1, 0.0);
  MPI_Allreduce(local.data(), max_radius_.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);

  // Types whose atoms all have one radius get tabulated prefactors (collective call).
  type_radius_.assign(ntypes + 1, -1.0);
  for (int t = 1; t <= ntypes; t++) {
    double radius = 0;
    if (atom->radius_consistency(t, radius) && radius > 0) type_radius_[t] = radius;
  }
  // Candidate pairs are gathered within reach + inner_skin_: a tenth of the neighbour
  // skin, so they are gathered again about ten times as often as LAMMPS would rebuild
  // its lists on the same motion (rarely: see candidates_still_valid), from far fewer
  // pairs than the list holds.
  inner_skin_ = 0.1 * neighbor->skin;
  // The close list's margin, a twentieth of that: the pairs in it but out of reach (a few
  // % of it) cost less than filtering the candidates every step, and it is built again
  // every ~150 steps in the seed's shear (a wider margin: rarer builds, but more pairs
  // out of reach in every step's loop).
  close_margin_ = 0.05 * inner_skin_;
  candidates_valid_ = false;
  type_prefactors_.assign((ntypes + 1) * (ntypes + 1), {});
  type_reach_sq_.assign(2 * (ntypes + 1) * (ntypes + 1), 0.0);    // twice: see gather
  type_candidate_sq_.assign((ntypes + 1) * (ntypes + 1), 0.0);
  type_close_sq_.assign((ntypes + 1) * (ntypes + 1), 0.0);
  for (int ti = 1; ti <= ntypes; ti++)
    for (int tj = 1; tj <= ntypes; tj++) {
      const int k = ti * (ntypes + 1) + tj;
      const double reach = max_radius_[ti] + max_radius_[tj] + lub_.h_cut;
      type_reach_sq_[k] = type_reach_sq_[k + (ntypes + 1) * (ntypes + 1)] = reach * reach;
      type_candidate_sq_[k] = (reach + inner_skin_) * (reach + inner_skin_);
      type_close_sq_[k] = (reach + close_margin_) * (reach + close_margin_);
      if (type_radius_[ti] > 0 && type_radius_[tj] > 0)
        type_prefactors_[k] =
            rheo::lubrication::pair_prefactors(type_radius_[ti], type_radius_[tj], lub_);
    }

  neighbor->request(this, instance_me);    // half list, like pair lubricate/poly's pairs
}

double PairLubricateBmpoly::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair coeffs are not set");
  return max_radius_[i] + max_radius_[j] + lub_.h_cut;
}

void PairLubricateBmpoly::setup()
{
  candidates_valid_ = false;    // atoms may have been sorted or exchanged since

  // Both the drag (u_inf at the atom's own image) and the pair terms (u_j - u_i with j a
  // ghost image across a sheared boundary) need velocities consistent across periodic
  // images: with a deforming box that holds only when fix deform remaps velocities.
  // (domain->deform_vremap is set in Domain::init, after Pair::init_style: hence here.)
  if (domain->deform_flag && !domain->deform_vremap)
    error->all(FLERR, "Pair lubricate/bmpoly requires fix deform with remap v: with remap x "
                      "or remap none, velocities of periodic images differ from the imposed "
                      "flow's (drag and pair terms would be wrong across the boundary)");
}

void PairLubricateBmpoly::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (eflag_global) pvector[0] = pvector[1] = 0.0;
  // Candidates may be reused unless LAMMPS rebuilt its lists or setup() ran (the same on
  // every rank), and then only after the displacement check (collective). With the drag
  // on, its loop over the owned atoms measures the displacements as well.
  // (Displacements since the close list's build: see the header.) A rebuild is told by
  // the list's build step, not only by ago: with `pair_modify compute no` this style
  // skips steps, and a rebuild may fall among them (owned and ghost atoms renumbered).
  // Owned atoms' radii are compared with those at the gathering (each candidate's
  // tabulation was decided then) in the same loop: a changed radius counts as an infinite
  // displacement, so every rank gathers again (a ghost's radius is its owner's, copied
  // by LAMMPS: checked on the owner's rank).
  const bool reuse = pair_terms_on_ && candidates_valid_ && neighbor->ago != 0 &&
      neighbor->lastcall == gathered_from_build_;
  double displacement_sq = 0;
  if (drag_on_)
    displacement_sq = reuse ? compute_drag<true>() : compute_drag<false>();
  else if (reuse)
    displacement_sq = owned_radii_unchanged() ? displacement_bound_sq(x_at_close_build_) : HUGE_VAL;
  if (pair_terms_on_) {
    bool rebuild_close = true;
    const bool valid = reuse && candidates_still_valid(displacement_sq, rebuild_close);
    if (!valid) {
      gather_candidates();
      rebuild_close = true;
      moved_at_close_build_ = 0;
    }
    compute_pair_terms(rebuild_close);
  }
}

/* ----------------------------------------------------------------------
   gather the candidate pairs from the neighbour list (see the header)
------------------------------------------------------------------------- */

void PairLubricateBmpoly::gather_candidates()
{
  const auto *x = rows<const Triple>(atom->x);
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int stride = atom->ntypes + 1;
  const bool dedupe_images = force->newton_pair == 0;

  if (dedupe_images) {
    owned_index_.clear();
    owned_index_.reserve(nlocal);
    for (int i = 0; i < nlocal; i++) owned_index_[tag[i]] = i;
  }

  candidates_.clear();
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    const Triple xi = x[i];
    const int row = type[i] * stride;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[j].x - xi.x, dy = x[j].y - xi.y, dz = x[j].z - xi.z;
      const int k = row + type[j];
      if (dx * dx + dy * dy + dz * dz >= type_candidate_sq_[k]) continue;
      int jw = j;
      if (dedupe_images && j >= nlocal) {
        jw = -1;    // owned by another rank: it evaluates the pair too
        const auto owner = owned_index_.find(tag[j]);
        if (owner != owned_index_.end() && tag[j] != tag[i]) {
          if (tag[i] > tag[j]) continue;    // kept from the owner's side instead
          jw = owner->second;
        }
      }
      // Tabulated prefactors when both radii are their types' (else k + ntypes_sq:
      // evaluated from their own radii).
      const bool tabulated = radius[i] == type_radius_[type[i]] && radius[j] == type_radius_[type[j]];
      candidates_.push_back({3 * i, 3 * j, jw >= 0 ? 3 * jw : -1, tabulated ? k : k + stride * stride});
    }
  }
  // Runs of one type pair (stable: within a run, the list's order).
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [](const Candidate &a, const Candidate &b) { return a.k < b.k; });
  tabulated_candidates_ = static_cast<int>(
      std::lower_bound(candidates_.begin(), candidates_.end(), stride * stride,
                       [](const Candidate &a, int k) { return a.k < k; }) -
      candidates_.begin());

  const double *x_flat = rows<const double>(atom->x);
  x_at_gathering_.assign(x_flat, x_flat + 3 * nlocal);
  radius_at_gathering_.assign(radius, radius + nlocal);
  std::memcpy(box_at_gathering_, domain->h, sizeof box_at_gathering_);
  // Images are at most ceil(cutghost / box length) boxes away (cutghost is in box
  // fractions for triclinic boxes).
  for (int d = 0; d < 3; d++) {
    const double length = domain->triclinic ? 1.0 : domain->prd[d];
    image_reach_[d] = domain->periodicity[d] ? static_cast<int>(std::ceil(comm->cutghost[d] / length)) : 0;
  }
  gathered_from_build_ = neighbor->lastcall;
  candidates_valid_ = true;
}

/* ----------------------------------------------------------------------
   true while no pair left out of the candidates can have come within reach:
   pairs outside the neighbour list stay beyond reach until LAMMPS rebuilds it; a listed
   pair left out was beyond reach + inner_skin_, and its distance has changed by at most
   D_i + D_j <= 2 D + S since (D: a bound on every owned atom's displacement on any rank,
   which bounds the owner of any ghost; S: largest displacement of a periodic image by the
   box change). d2: this rank's bound on the squared displacements since the close list's
   build (see displacement_bound_sq; D is at most its root plus moved_at_close_build_);
   collective on several ranks.
------------------------------------------------------------------------- */

double PairLubricateBmpoly::displacement_bound_sq(const std::vector<double> &positions) const
{
  const int nlocal = atom->nlocal;
  if (3 * nlocal != static_cast<int>(positions.size())) return HUGE_VAL;
  const double *x = rows<const double>(atom->x);
  const double *x0 = positions.data();
  Vec3 largest{0, 0, 0};
  for (int m = 0; m < 3 * nlocal; m += 3) {
    const double dx = x[m] - x0[m], dy = x[m + 1] - x0[m + 1], dz = x[m + 2] - x0[m + 2];
    largest = {larger(dx * dx, largest.x), larger(dy * dy, largest.y), larger(dz * dz, largest.z)};
  }
  return largest.x + largest.y + largest.z;
}

bool PairLubricateBmpoly::owned_radii_unchanged() const
{
  const int nlocal = atom->nlocal;
  if (static_cast<int>(radius_at_gathering_.size()) != nlocal) return false;
  for (int i = 0; i < nlocal; i++)
    if (atom->radius[i] != radius_at_gathering_[i]) return false;
  return true;
}

double PairLubricateBmpoly::image_shift(const double *h0) const
{
  // Box vectors a = (h0, 0, 0), b = (h5, h1, 0), c = (h4, h3, h2) (Voigt order).
  const double *h = domain->h;
  const double da = std::fabs(h[0] - h0[0]);
  const double db = std::sqrt((h[5] - h0[5]) * (h[5] - h0[5]) + (h[1] - h0[1]) * (h[1] - h0[1]));
  const double dc = std::sqrt((h[4] - h0[4]) * (h[4] - h0[4]) + (h[3] - h0[3]) * (h[3] - h0[3]) +
                              (h[2] - h0[2]) * (h[2] - h0[2]));
  return image_reach_[0] * da + image_reach_[1] * db + image_reach_[2] * dc;
}

bool PairLubricateBmpoly::candidates_still_valid(double d2, bool &rebuild_close)
{
  if (comm->nprocs > 1) {
    double all = 0;
    MPI_Allreduce(&d2, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    d2 = all;
  }
  const double moved = std::sqrt(d2);    // since the close list's build
  const bool valid =
      2 * (moved + moved_at_close_build_) + image_shift(box_at_gathering_) < inner_skin_;
  rebuild_close = !(2 * moved + image_shift(box_at_close_build_) < close_margin_);
  if (valid && rebuild_close) {
    // The displacement since the gathering, for the bound above until the next build
    // (collective: every rank takes this branch together).
    double since_gathering = displacement_bound_sq(x_at_gathering_);
    if (comm->nprocs > 1) {
      double all = 0;
      MPI_Allreduce(&since_gathering, &all, 1, MPI_DOUBLE, MPI_MAX, world);
      since_gathering = all;
    }
    moved_at_close_build_ = std::sqrt(since_gathering);
  }
  return valid;
}

/* ----------------------------------------------------------------------
   pairwise lubrication on the particles' own relative motion (Ball & Melrose)
------------------------------------------------------------------------- */


// The reference loop: the close pairs one at a time, in the list's order (the vector
// variants do the first ones in lanes: close_pairs_in_lanes).
void PairLubricateBmpoly::close_pairs(int c0)
{
  double **x = atom->x;
  for (int c = c0; c < nclose_; c++) {
    const Candidate &pair = close_[c];
    const int i = pair.i3 / 3, j = pair.j3 / 3;
    const int jw = pair.jw3 >= 0 ? pair.jw3 / 3 : -1;
    const double delx = x[j][0] - x[i][0];    // i to j
    const double dely = x[j][1] - x[i][1];
    const double delz = x[j][2] - x[i][2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    if (!(rsq < type_reach_sq_[pair.k])) continue;
    pair_within_reach(i, j, jw, type_prefactors_[pair.k], delx, dely, delz, rsq);
  }
}

// Out of line: rare (radii changed during a run), and kept out of compute_pair_terms.
__attribute__((noinline)) void PairLubricateBmpoly::own_radii_pair_loads(const Candidate &c)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int i = c.i3 / 3, j = c.j3 / 3, jw = c.jw3 >= 0 ? c.jw3 / 3 : -1;
  const double delx = x[j][0] - x[i][0];    // i to j
  const double dely = x[j][1] - x[i][1];
  const double delz = x[j][2] - x[i][2];
  const double rsq = delx * delx + dely * dely + delz * delz;
  const double reach = radius[i] + radius[j] + lub_.h_cut;
  if (rsq >= reach * reach) return;
  pair_within_reach(i, j, jw, rheo::lubrication::pair_prefactors(radius[i], radius[j], lub_),
                    delx, dely, delz, rsq);
}

inline void PairLubricateBmpoly::pair_within_reach(int i, int j, int jw,
                                                   const rheo::lubrication::PairPrefactors &p,
                                                   double delx, double dely, double delz,
                                                   double rsq)
{
  double **v = atom->v;
  double **omega = atom->omega;
  double **f = atom->f;
  double **torque = atom->torque;

  const double r = std::sqrt(rsq);
  const double gap = r - 2.0 * p.half_radius_sum;    // surface gap
  if (!(gap < lub_.h_cut)) return;    // zero resistance

  // contact statistics: a pair split across ranks under newton off is seen by both,
  // half each
  if (eflag_global && gap < 0) {
    const double weight = jw >= 0 ? 1.0 : 0.5;
    pvector[0] -= weight * gap;
    pvector[1] += weight;
  }

  // resistances at this gap, and the loads on the pair's relative motion
  const auto resistance = rheo::lubrication::close_pair_resistance(p, gap, lub_);
  const double rinv = 1.0 / r;
  const Vec3 n{delx * rinv, dely * rinv, delz * rinv};
  const Vec3 du{v[j][0] - v[i][0], v[j][1] - v[i][1], v[j][2] - v[i][2]};
  const Vec3 wi{omega[i][0], omega[i][1], omega[i][2]};
  const Vec3 wj{omega[j][0], omega[j][1], omega[j][2]};
  const auto loads = rheo::lubrication::pair_loads(resistance, n, {du, wi, wj});
  const Vec3 fi = loads.force_i;

  f[i][0] += fi.x;
  f[i][1] += fi.y;
  f[i][2] += fi.z;
  torque[i][0] += loads.torque_i.x;
  torque[i][1] += loads.torque_i.y;
  torque[i][2] += loads.torque_i.z;
  if (jw >= 0) {
    f[jw][0] -= fi.x;
    f[jw][1] -= fi.y;
    f[jw][2] -= fi.z;
    torque[jw][0] += loads.torque_j.x;
    torque[jw][1] += loads.torque_j.y;
    torque[jw][2] += loads.torque_j.z;
  }

  // symmetric pair virial (x_i - x_j) (x) F_i (LAMMPS reports P = -sigma from it):
  // tallied on jw when it receives j's loads (the whole pair here), else half on i
  if (vflag_either)
    v_tally_tensor(i, jw >= 0 ? jw : j, atom->nlocal, force->newton_pair, -delx * fi.x,
                   -dely * fi.y, -delz * fi.z, -0.5 * (delx * fi.y + dely * fi.x),
                   -0.5 * (delx * fi.z + delz * fi.x), -0.5 * (dely * fi.z + delz * fi.y));
}

void PairLubricateBmpoly::build_close_list()
{
  const auto *x = rows<const Triple>(atom->x);
  const double *reach_sq = type_close_sq_.data();
  // Tabulated candidates within reach + close_margin_ go to close_ (the others, own radii,
  // at the end of candidates_, check their reach themselves each step).
  const int ntabulated = tabulated_candidates_;
  if (close_.size() < static_cast<size_t>(ntabulated + 7)) close_.resize(ntabulated + 7);
  const Candidate *candidates = candidates_.data();
  Candidate *close = close_.data();
  int nclose = 0;
  int m = filter_in_lanes(nclose, reach_sq);
  for (; m < ntabulated; m++) {
    const Candidate &c = candidates[m];
    const double *xi = &x[0].x + c.i3, *xj = &x[0].x + c.j3;
    const double dx = xj[0] - xi[0], dy = xj[1] - xi[1], dz = xj[2] - xi[2];
    if (dx * dx + dy * dy + dz * dz >= reach_sq[c.k]) continue;
    close[nclose++] = c;
  }
  // Padded to whole groups of the widest vector loop in use, so that it also does the
  // last pairs (in the reference loop std::fma is a libm call): copies of the last pair
  // with type pair 0, whose reach is 0 (there is no type 0) and prefactors zero, so out
  // of reach, adding zero loads, and nothing to j.
  if (nclose > 0) {
    const Candidate last = close[nclose - 1];
    while (nclose % close_list_lanes_ != 0) close[nclose++] = {last.i3, last.j3, -1, padding};
  }
  nclose_ = nclose;
  const double *x_flat = rows<const double>(atom->x);
  x_at_close_build_.assign(x_flat, x_flat + 3 * atom->nlocal);
  std::memcpy(box_at_close_build_, domain->h, sizeof box_at_close_build_);
}

void PairLubricateBmpoly::compute_pair_terms(bool rebuild_close)
{
  if (rebuild_close) build_close_list();
  const Candidate *candidates = candidates_.data();
  for (size_t m = tabulated_candidates_; m < candidates_.size(); m++)
    own_radii_pair_loads(candidates[m]);
  // The close list pair after pair in the list's order, whichever loop does them.
  close_pairs(close_pairs_in_lanes(0));
}

/* ----------------------------------------------------------------------
   one-body Stokes drag against u_inf = Gamma (x - x_lo) + u_lo from the box deformation,
   and its stresslet -(20/3) pi eta a^3 E_inf in the virial
------------------------------------------------------------------------- */

// The reference loop over the owned atoms from i0 (the vector variants do the first ones
// in lanes: drag_in_lanes); with measure_displacement, their squared displacements
// since the close list's build along x, y and z go into the largest ones.
template <bool measure_displacement>
void PairLubricateBmpoly::drag_atoms(int i0, const DragFlow &flow, Vec3 &largest_sq)
{
  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  double **f = atom->f;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const auto *x0 = reinterpret_cast<const Triple *>(x_at_close_build_.data());
  const auto &g = flow.gradient;
  const int nlocal = atom->nlocal;

  for (int i = i0; i < nlocal; i++) {
    const double dx = x[i][0] - flow.lo.x, dy = x[i][1] - flow.lo.y, dz = x[i][2] - flow.lo.z;
    const Vec3 u_inf{flow.u_lo.x + (g[0][0] * dx + g[0][1] * dy + g[0][2] * dz),
                     flow.u_lo.y + (g[1][1] * dy + g[1][2] * dz), flow.u_lo.z + g[2][2] * dz};
    const Vec3 vi{v[i][0], v[i][1], v[i][2]};
    const Vec3 w_rel{omega[i][0] - flow.omega_inf.x, omega[i][1] - flow.omega_inf.y,
                     omega[i][2] - flow.omega_inf.z};
    const auto drag = rheo::lubrication::stokes_drag(radius[i], lub_.viscosity, vi - u_inf, w_rel);
    f[i][0] += drag.force.x;
    f[i][1] += drag.force.y;
    f[i][2] += drag.force.z;
    torque[i][0] += drag.torque.x;
    torque[i][1] += drag.torque.y;
    torque[i][2] += drag.torque.z;
    if (measure_displacement) {
      const double ex = x[i][0] - x0[i].x, ey = x[i][1] - x0[i].y, ez = x[i][2] - x0[i].z;
      largest_sq = {larger(ex * ex, largest_sq.x), larger(ey * ey, largest_sq.y),
                    larger(ez * ez, largest_sq.z)};
      if (radius[i] != radius_at_gathering_[i]) largest_sq.x = HUGE_VAL;
    }
  }
}

template <bool measure_displacement> double PairLubricateBmpoly::compute_drag()
{
  const int nlocal = atom->nlocal;
  const auto imposed = rheo::lubrication::ImposedFlow::from_box(
      domain->h_inv, domain->h_rate, domain->h_ratelo, domain->boxlo);
  // u_inf = u_lo + Gamma (x - x_lo) as in ImposedFlow::velocity_at, without the zero
  // lower triangle of Gamma (LAMMPS's box matrix is upper triangular): same numbers.
  DragFlow flow;
  std::memcpy(flow.gradient, imposed.gradient, sizeof flow.gradient);
  flow.lo = imposed.origin;
  flow.u_lo = imposed.origin_velocity;
  flow.omega_inf = imposed.angular_velocity();
  const auto &g = flow.gradient;
  flow.xy_shear = g[0][0] == 0 && g[0][2] == 0 && g[1][1] == 0 && g[1][2] == 0 && g[2][2] == 0;
  double strain_rate[6];
  imposed.strain_rate(strain_rate);

  if (measure_displacement && (3 * nlocal != static_cast<int>(x_at_close_build_.size()) ||
                               nlocal != static_cast<int>(radius_at_gathering_.size()))) {
    compute_drag<false>();
    return HUGE_VAL;    // atoms changed: gather again
  }
  Vec3 largest_sq{0, 0, 0};
  drag_atoms<measure_displacement>(drag_in_lanes(0, flow, measure_displacement, largest_sq), flow,
                                   largest_sq);

  if (vflag_either) {
    const double *radius = atom->radius;
    for (int i = 0; i < nlocal; i++) {
      const double s = -rheo::lubrication::stresslet_coefficient(radius[i], lub_.viscosity);
      if (vflag_global)
        for (int k = 0; k < 6; k++) virial[k] += s * strain_rate[k];
      if (vflag_atom)
        for (int k = 0; k < 6; k++) vatom[i][k] += s * strain_rate[k];
    }
  }
  return largest_sq.x + largest_sq.y + largest_sq.z;
}
