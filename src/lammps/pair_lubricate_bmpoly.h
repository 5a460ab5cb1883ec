/* ----------------------------------------------------------------------
   pair_style lubricate/bmpoly: pairwise lubrication between spheres of any radii plus
   one-body Stokes drag against the flow imposed by fix deform, for dense suspensions
   (Ness, "Simulating dense granular suspension rheology using LAMMPS").

     pair_style lubricate/bmpoly mu flaglog flagfld h_min h_cut flagHI flagVF
     pair_coeff * *

   Gaps h_min, h_cut are surface gaps in distance units. The physics lives in
   lubrication_resistance.h; this class gathers pairs, applies loads and tallies the
   virial. Registered at run time by rheo::register_styles().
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

  static Pair *creator(class LAMMPS *lmp) { return new PairLubricateBmpoly(lmp); }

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
  // The same per type pair k, as the vector loops' groups of one type pair read them:
  // the ten prefactors and then reach_sq, each repeated splat_width times, from
  // type_splat_[(k * splat_fields + field) * splat_width] (a load of as many lanes,
  // which the products take as a memory operand, instead of a load and a broadcast).
  static constexpr int splat_fields = 11, splat_width = 8;
  std::vector<double> type_splat_;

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
  // on), so that the close pairs come in runs of one type pair: four pairs of a run share
  // their prefactors, read from type_splat_ instead of gathered lane by lane.
  std::vector<Candidate> candidates_;
  int tabulated_candidates_ = 0;
  // Close list: the tabulated candidates within reach + close_margin_ (per type pair:
  // type_close_sq_) when the list was built, a second, smaller skin inside the candidates'.
  // Built again when 2 D' + S' reaches close_margin_ (D', S' as D, S above, since the
  // build), i.e. every ~150 steps instead of filtering the candidates every step;
  // each step's close-pair loop tests reach itself, and pairs out of reach get zero loads.
  // D <= D' + moved_at_close_build_ (the bound on the displacements since the gathering
  // when the list was built), so the displacement measured each step is D' only.
  // nclose_ includes the padding to whole vector groups (type pair `padding`, see
  // build_close_list).
  std::vector<Candidate> close_;
  int nclose_ = 0;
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
  // What the close-pair loops read and write, taken once per call rather than from the
  // members in every group: with no energy or virial to tally (tally = false) the loops
  // call nothing, and these stay in registers.
  struct CloseArrays {
    const Candidate *close;
    const rheo::lubrication::PairPrefactors *prefactors;
    const double *reach_sq;
    const double *splat;    // type_splat_
    const double *x, *v, *omega;
    double *f, *torque;
    rheo::lubrication::Settings settings;
  };
  CloseArrays close_arrays() const;
  template <class R, bool one_type_pair, bool tally> void close_pair_loads(const CloseArrays &a, int c);
  // close_pair_loads in three parts: the geometry (square root, 1/r), false if no lane is
  // within reach; the resistances (1/h, log), zero for lanes out of reach; then the loads.
  // The vector loops run each of the first two over a block of pairs before the next, so
  // that the dependency chains of different pairs overlap.
  template <class R> struct CloseStage {
    rheo::lubrication::PairResistanceT<R> resistance;
    rheo::lubrication::Vec3T<R> n;
    R gap;
    R within;    // vector lanes: all bits set where within reach
  };
  template <class R, bool one_type_pair>
  bool close_pair_geometry(const CloseArrays &a, int c, CloseStage<R> &s) const;
  template <class R, bool one_type_pair>
  void close_pair_resistances(const CloseArrays &a, int c, CloseStage<R> &s) const;
  // tally: energy (contact statistics) or virial asked for on this step.
  template <class R, bool tally> void close_pair_apply(const CloseArrays &a, int c, const CloseStage<R> &s);
  template <class R, bool tally> int close_pairs_in_blocks(int c0, int nclose);
  int close_pair_loads_avx2(int c0, int nclose);
  int close_pair_loads_avx512(int nclose);
  int filter_avx2(int &nclose, const double *reach_sq);
  void own_radii_pair_loads(const Candidate &c);
  bool use_avx2_ = false;    // the CPU has AVX2 and FMA (set at init)
  bool use_avx512_ = false;    // and AVX-512 F, DQ, VL
  // Adds the drag; returns displacement_bound_sq(x_at_close_build_) when asked to measure
  // it (one loop over the atoms), or HUGE_VAL if an owned atom's radius is not the one at
  // the gathering.
  template <bool measure_displacement> double compute_drag();
  struct DragFlow {    // the imposed flow of this step
    double gradient[3][3];
    rheo::lubrication::Vec3 lo, u_lo, omega_inf;
    bool xy_shear;    // Gamma_xy is the gradient's only nonzero entry (or there is none)
  };
  // largest_sq: per axis, the largest squared displacement since the close list's build.
  template <class R, bool measure_displacement>
  void drag_atoms(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);
  // drag_atoms for consecutive atoms as whole rows, Lanes<R>::count at a time (Double4
  // in drag_avx2, Double8 in drag_avx512); returns the end.
  template <class R, bool measure_displacement, bool xy_shear>
  int drag_rows(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);
  template <bool measure_displacement>
  int drag_avx2(int i0, const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);
  template <bool measure_displacement>
  int drag_avx512(const DragFlow &flow, rheo::lubrication::Vec3 &largest_sq);
};

}    // namespace LAMMPS_NS

#endif
