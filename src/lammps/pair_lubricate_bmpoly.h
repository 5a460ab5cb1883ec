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
  struct ClosePair {
    int i, j;
  };
  std::vector<ClosePair> close_;    // listed pairs within reach, this step (scratch)

  void allocate();
  void compute_pair_terms();
  void compute_drag();
};

}    // namespace LAMMPS_NS

#endif
