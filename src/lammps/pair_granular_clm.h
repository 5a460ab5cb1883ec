/* ----------------------------------------------------------------------
   pair_style granular/clm: frictional contacts under the critical load model of Seto,
   Mari, Morris & Denn (PRL 111, 218301, 2013), LF_DEM's friction model 2, for stress-
   activated friction (shear thickening).

     pair_style granular/clm
     pair_coeff I J kn damp_n kt damp_t mu F_CL

   All six numbers are required, >= 0 (kn, kt > 0). Types I != J not given mix
   geometrically, as pair granular does.

   With F_CL = 0 this is exactly pair granular's
     pair_coeff I J hooke kn damp_n tangential linear_history kt damp_t mu
   (default damping model viscoelastic; no rolling or twisting): the same formulas in the
   same order, with the history kept by a fix NEIGH_HISTORY as granular keeps it. Per
   touching pair of overlap delta = r_i + r_j - r:
     normal:      F = kn delta - damp_n meff sqrt(delta Reff) v_n
     tangential:  spring xi (accumulated tangential surface displacement, rotated into
                  the contact plane), F_t = -kt xi - damp_t damp_n meff sqrt(delta Reff) v_t
   The critical load rule, on the spring part F_n = kn delta of the normal force:
   - F_n < F_CL: frictionless; no tangential force and xi is set to zero (the contact
     starts again from no stretch when it becomes frictional);
   - F_n >= F_CL: |F_t| is capped at mu (|F| - F_CL), F the whole normal force as in
     granular's cap (= mu (F_n - F_CL) with damp_n = 0, LF_DEM's choice; some papers cap
     at mu F_n instead: docs/physics.md). A cap below zero counts as zero.

   `compute ID all pair granular/clm` gives, on energy steps (summed over ranks):
     [1] frictional contacts (touching, F_n >= F_CL), [2] touching pairs,
     [3] sliding contacts (frictional, tangential force at the cap).
   Coefficients are written to restart files; the history goes with fix NEIGH_HISTORY.
   Not supported (refused): fix rigid (granular's rigid-body masses).
------------------------------------------------------------------------- */

#ifndef RHEO_PAIR_GRANULAR_CLM_H
#define RHEO_PAIR_GRANULAR_CLM_H

#include "pair.h"

namespace LAMMPS_NS {

class PairGranularCLM : public Pair {
 public:
  explicit PairGranularCLM(class LAMMPS *);
  ~PairGranularCLM() override;
  static Pair *creator(class LAMMPS *lmp) { return new PairGranularCLM(lmp); }

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void reset_dt() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  // ID of the fix NEIGH_HISTORY holding the tangential springs xi (3 values per
  // neighbour). Fixed, as pair granular's, so that a restart file written by one LAMMPS
  // instance restores the springs in another (instance_me counts per process): hence at
  // most one granular/clm per simulation.
  static constexpr const char *history_fix_id = "NEIGH_HISTORY_GRANULAR_CLM";

 protected:
  static constexpr int size_history = 3;
  enum Coefficient { KN, DAMP_N, KT, DAMP_T, MU, F_CL, NCOEFF };
  double ***coeffs = nullptr;    // [I][J][Coefficient]
  double *maxrad = nullptr;      // per type, largest radius over all atoms (for the cutoff)
  double dt = 0.0;
  int freeze_group_bit = 0;

  class FixDummy *fix_dummy = nullptr;
  class FixNeighHistory *fix_history = nullptr;

  void allocate();
};

}    // namespace LAMMPS_NS

#endif
