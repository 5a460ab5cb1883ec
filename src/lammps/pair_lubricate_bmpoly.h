/* ----------------------------------------------------------------------
   pair_style lubricate/bmpoly: pairwise lubrication between spheres of any radii plus
   one-body Stokes drag against the flow imposed by fix deform, for dense suspensions
   (Ness, "Simulating dense granular suspension rheology using LAMMPS").

     pair_style lubricate/bmpoly mu flaglog flagfld h_min h_cut flagHI flagVF
     pair_coeff * *

   Gaps h_min, h_cut are surface gaps in distance units. The physics lives in
   lubrication_resistance.h; this class gathers pairs, applies loads and tallies the
   virial. It is the reference: plain loops over the close pairs (close_pairs) and the
   atoms (drag_atoms). pair_lubricate_bmpoly_simd.h derives the vector variants, which
   do the same in four or eight lanes; create_pair_lubricate_bmpoly there chooses one per
   CPU, and rheo::register_styles() registers it at run time.
------------------------------------------------------------------------- */

#ifndef RHEO_PAIR_LUBRICATE_BMPOLY_H
#define RHEO_PAIR_LUBRICATE_BMPOLY_H

#include <unordered_map>
#include <vector>

#include "lammps/lubrication_resistance.h"
#include "pair.h"

namespace LAMMPS_NS {

class PairLubricateBmpoly : public Pair {
 public:
  explicit PairLubricateBmpoly(class LAMMPS *);
  ~PairLubricateBmpoly() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;

 protected:
  rheo::lubrication::Settings lub_;
  bool drag_on_ = true;      // flagfld: one-body Stokes drag and its stresslet
  bool pair_terms_on_ = true;  // flagHI: pairwise lubrication
  std::vector<double> max_radius_;  // per type, over all atoms: bounds the cutoff

  // Per type pair (ntypes + 1)^2, filled in init_style. type_radius_[t] is the radius of
  // every atom of type t, or -1 when the type's radii differ. type_reach_sq_ holds
  // (max r_i + max r_j + h_cut)^2, the early rejection of listed pairs; type_prefactors_
  // the prefactors, used only for pairs whose two radii equal type_radius_ (checked per
  // pair, so radii changed during a run stay correct: such pairs are evaluated from
  // their own radii).
  std::vector<double> type_radius_;
  std::vector<rheo::lubrication::PairPrefactors> type_prefactors_;
  std::vector<double> type_reach_sq_;

  // Candidate pairs: the listed pairs within reach + inner_skin_ (per type pair:
  // type_candidate_sq_) when they were gathered. Valid until LAMMPS rebuilds its lists or
  // atoms move enough that a pair left out could come within reach: each step checks
  // that 2 D + S < inner_skin_, D a bound on the displacements of owned atoms since the
  // gathering (over all ranks: see displacement_bound_sq), S a bound on how far periodic
  // images moved with the box.
  // Most listed pairs (skin 0.3 against h_cut 0.05 in the seed) are then never looked at.
  // With newton off, a pair between an atom and the image of another atom owned by the
  // same rank is kept once, from the atom of smaller ID, and j's loads go to the owner
  // (the pair is otherwise evaluated twice, once from each side).
  // Atoms are held as 3 x their index, the offset of their row in x, v, f, ... (one
  // instruction less per access in the loops).
  struct Candidate {
    int i3;     // owned atom
    int j3;     // partner: owned or ghost, whose position and velocities are used
    int jw3;    // atom receiving j's loads here (j, its owner, or -1: only i's loads)
    int k;     // type pair index, itype * (ntypes + 1) + jtype, + (ntypes + 1)^2 when
               // the radii were not their types' at the gathering (own prefactors)
  };
  // k of the close list's padding (see build_close_list): no type 0, so reach 0.
  static constexpr int padding = 0;
  // Sorted by k at the gathering (own-prefactor pairs last, from tabulated_candidates_
  // on), so that the close pairs come in runs of one type pair: the vector loops' groups
  // within a run share their prefactors instead of gathering them lane by lane.
  std::vector<Candidate> candidates_;
  int tabulated_candidates_ = 0;
  // Close list: the tabulated candidates within reach + close_margin_ (per type pair:
  // type_close_sq_) when the list was built, a second, smaller skin inside the candidates'.
  // Built again when 2 D' + S' reaches close_margin_ (D', S' as D, S above, since the
  // build), i.e. every ~150 steps instead of filtering the candidates every step;
  // each step's close-pair loop tests reach itself, and pairs out of reach get zero loads.
  // D <= D' + moved_at_close_build_ (the bound on the displacements since the gathering
  // when the list was built), so the displacement measured each step is D' only.
  // nclose_ includes the padding to whole groups of close_list_lanes_ (type pair
  // `padding`, see build_close_list).
  std::vector<Candidate> close_;
  int nclose_ = 0;
  int close_list_lanes_ = 1;    // pairs per group of the widest vector loop (subclasses)
  std::vector<double> type_candidate_sq_, type_close_sq_;
  std::vector<double> x_at_gathering_;    // owned atoms' positions, 3 per atom
  std::vector<double> x_at_close_build_;    // the same at the close list's build
  std::vector<double> radius_at_gathering_;    // owned atoms' radii (ghosts': their owners')
  double box_at_gathering_[6] = {};       // domain->h
  double box_at_close_build_[6] = {};
  double moved_at_close_build_ = 0;
  int image_reach_[3] = {};               // periodic images a ghost can be away, per axis
  double inner_skin_ = 0, close_margin_ = 0;
  bool candidates_valid_ = false;
  bigint gathered_from_build_ = -1;    // neighbor->lastcall of the list they came from
  std::unordered_map<tagint, int> owned_index_;    // scratch of gather_candidates

  void gather_candidates();
  // d2: this rank's bound on the squared displacements since the close list's build;
  // sets rebuild_close (collective, the same on every rank).
  bool candidates_still_valid(double d2, bool &rebuild_close);
  double image_shift(const double *box_then) const;
  // Bound on the squared displacement of every owned atom since positions x0 (3 per atom)
  // were taken: the sum over x, y and z of the largest squared displacement along each.
  // (>= each atom's, and <= 3 times the largest; in shear the flow direction's dominates.
  // The drag loops take it per slot of whole rows, without transposing them.)
  double displacement_bound_sq(const std::vector<double> &x0) const;
  // Owned atoms' radii as at the gathering (the drag loops check this themselves).
  bool owned_radii_unchanged() const;
  void allocate();
  void build_close_list();
  void compute_pair_terms(bool rebuild_close);
  // The reference loop over close_[c0, nclose_), one pair at a time.
  void close_pairs(int c0);
  // A pair whose radii are not its types' (changed during a run): its own prefactors.
  void own_radii_pair_loads(const Candidate &c);
  // The loads of one pair (i, j) within reach (rsq: |x_j - x_i|^2 < reach^2), with j's
  // loads to jw (-1: none here): the reference loop's body.
  void pair_within_reach(int i, int j, int jw, const rheo::lubrication::PairPrefactors &p,
                         double delx, double dely, double delz, double rsq);
  // Adds the drag; returns displacement_bound_sq(x_at_close_build_) when asked to measure
  // it (one loop over the atoms), or HUGE_VAL if an owned atom's radius is not the one at
  // the gathering.
  template <bool measure_displacement> double compute_drag();
  struct DragFlow {    // the imposed flow of this step
    double gradient[3][3];
    rheo::lubrication::Vec3 lo, u_lo, omega_inf;
    bool xy_shear;    // Gamma_xy is the gradient's only nonzero entry (or there is none)
  };
  // The reference loop over the owned atoms from i0; largest_sq: per axis, the largest
  // squared displacement since the close list's build.
  template <bool measure_displacement>
  void drag_atoms(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);

  // The vector variants' parts of the loops above (pair_lubricate_bmpoly_simd.h): each
  // does the first items in whole groups of lanes and returns where the reference loop
  // takes over. Here: none.
  virtual int close_pairs_in_lanes(int c0) { return c0; }
  virtual int filter_in_lanes(int & /*nclose*/, const double * /*reach_sq*/) { return 0; }
  virtual int drag_in_lanes(int i0, const DragFlow & /*flow*/, bool /*measure_displacement*/,
                            rheo::lubrication::Vec3 & /*largest_sq*/) { return i0; }

  // Row 0 of a LAMMPS per-atom (n x 3) array: memory->create allocates it as one
  // contiguous block, so it can be read as n rows of 3 (one load less per access than
  // a[j][k]).
  template <class T> static T *rows(double **a) {
    return a ? reinterpret_cast<T *>(a[0]) : nullptr;
  }
};

}    // namespace LAMMPS_NS

#endif
